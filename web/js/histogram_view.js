// The histograms under the TF editor, on the same value axis: the data histogram (linear, log or percentile scale),
// the live visibility histogram of the current view, the previous TF's ghosted, the goal, the brushed interval.
import { prepareCanvas } from './canvas.js';
const PAD = { left: 40, right: 10, top: 10, bottom: 20 };

export class HistogramView {
  // onHover(bin | null), onBrush([x0, x1] | null)
  constructor(canvas, tooltip, onHover, onBrush) {
    this.canvas = canvas;
    this.tooltip = tooltip;
    this.onHover = onHover;
    this.onBrush = onBrush;
    this.counts = [];           // the data histogram
    this.dataScale = 'log';
    this.visScale = 'linear';
    this.current = null;        // the latest histogram answer's view 0
    this.previous = null;       // the one before (ghosted)
    this.goal = null;           // goal M per bin
    this.interval = null;       // [x0, x1]
    this.rayBins = null;        // per bin visibility along a clicked ray
    this.hoverBin = null;
    this.brushing = null;
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
    canvas.addEventListener('pointerleave', () => this.leave());
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  setVisibility(view) {
    if (this.current && JSON.stringify(this.current.visibility) !== JSON.stringify(view.visibility)) this.previous = this.current;
    this.current = view;
    this.draw();
  }

  plot() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    return { x0: PAD.left, x1: w - PAD.right, y0: PAD.top, y1: h - PAD.bottom };
  }
  xOf(px) {
    const p = this.plot();
    return Math.min(1, Math.max(0, (px - p.x0) / (p.x1 - p.x0)));
  }
  local(e) {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }
  binAt(px) {
    if (!this.current) return null;
    const bins = this.current.visibility.length;
    return Math.min(bins - 1, Math.floor(this.xOf(px) * bins));
  }

  down(e) {
    this.canvas.setPointerCapture(e.pointerId);
    const x = this.xOf(this.local(e)[0]);
    this.brushing = { from: x };
    this.interval = [x, x];
    this.draw();
  }
  move(e) {
    const [px, py] = this.local(e);
    if (this.brushing) {
      const x = this.xOf(px);
      this.interval = [Math.min(this.brushing.from, x), Math.max(this.brushing.from, x)];
      this.draw();
      return;
    }
    const bin = this.binAt(px);
    if (bin !== this.hoverBin) {
      this.hoverBin = bin;
      this.onHover(bin);
      this.draw();
    }
    this.showTooltip(bin, px, py);
  }
  up() {
    if (!this.brushing) return;
    this.brushing = null;
    const [x0, x1] = this.interval;
    if (x1 - x0 < 1e-3) this.interval = null;  // a click, not a brush: clears the interval
    this.draw();
    this.onBrush(this.interval);
  }
  leave() {
    this.hoverBin = null;
    this.tooltip.hidden = true;
    this.onHover(null);
    this.draw();
  }

  // Per bin: the value range, M_b (absolute), M_b relative to the largest and S_b's share of the view's visibility.
  showTooltip(bin, px, py) {
    if (bin === null || !this.current) { this.tooltip.hidden = true; return; }
    const v = this.current, bins = v.visibility.length;
    const max = Math.max(...v.visibility), total = v.visibility_sum.reduce((s, x) => s + x, 0);
    const [lo, hi] = this.range || [0, 1];
    const a = lo + (bin / bins) * (hi - lo), b = lo + ((bin + 1) / bins) * (hi - lo);
    const rows = [
      `bin ${bin}: values ${a.toPrecision(4)} – ${b.toPrecision(4)}`,
      `visibility M = ${v.visibility[bin].toExponential(4)}`,
      `relative: ${max > 0 ? ((100 * v.visibility[bin]) / max).toFixed(1) : 0}% of the largest bin`,
      `share of visible mass: ${total > 0 ? ((100 * v.visibility_sum[bin]) / total).toFixed(2) : 0}%`,
      `samples C = ${v.count[bin]}`,
    ];
    if (this.previous) rows.push(`previous TF: M = ${this.previous.visibility[bin].toExponential(4)}`);
    if (this.goal) rows.push(`goal: M = ${this.goal[bin].toExponential(4)}`);
    this.tooltip.textContent = rows.join('\n');
    this.tooltip.hidden = false;
    this.tooltip.style.left = `${px + 14}px`;
    this.tooltip.style.top = `${py + 8}px`;
  }

  dataHeights() {
    const c = this.counts;
    if (!c.length) return [];
    if (this.dataScale === 'percentile') {
      // Each bin's rank among the bins: small counts stay visible beside a dominant background.
      const sorted = [...c].sort((a, b) => a - b);
      return c.map((v) => (sorted.lastIndexOf(v) + 1) / c.length);
    }
    const f = this.dataScale === 'log' ? (v) => Math.log10(1 + v) : (v) => v;
    const max = Math.max(...c.map(f));
    return c.map((v) => (max > 0 ? f(v) / max : 0));
  }

  draw() {
    const canvas = prepareCanvas(this.canvas);
    if (!canvas) return;
    const { g, w, h } = canvas;
    const p = this.plot(), pw = p.x1 - p.x0, ph = p.y1 - p.y0;
    g.fillStyle = '#15171c';
    g.fillRect(p.x0, p.y0, pw, ph);
    const heights = this.dataHeights();
    g.fillStyle = 'rgba(120,130,150,0.45)';
    heights.forEach((v, i) => {
      const x = p.x0 + (i / heights.length) * pw;
      g.fillRect(x, p.y1 - v * ph, pw / heights.length + 0.5, v * ph);
    });
    if (this.interval) {
      const [x0, x1] = this.interval;
      g.fillStyle = 'rgba(255,179,71,0.18)';
      g.fillRect(p.x0 + x0 * pw, p.y0, Math.max(1, (x1 - x0) * pw), ph);
    }
    const series = [this.current?.visibility, this.previous?.visibility, this.goal].filter(Boolean);
    const vmax = Math.max(1e-300, ...series.flat());
    const yv = (v) => {
      const t = this.visScale === 'log' ? Math.log10(1 + 999 * v / vmax) / 3 : v / vmax;
      return p.y1 - t * ph * 0.95;
    };
    const steps = (values, style, width, dash = []) => {
      g.strokeStyle = style;
      g.lineWidth = width;
      g.setLineDash(dash);
      g.beginPath();
      values.forEach((v, i) => {
        const xa = p.x0 + (i / values.length) * pw, xb = p.x0 + ((i + 1) / values.length) * pw;
        if (i === 0) g.moveTo(xa, yv(v)); else g.lineTo(xa, yv(v));
        g.lineTo(xb, yv(v));
      });
      g.stroke();
      g.setLineDash([]);
      g.lineWidth = 1;
    };
    if (this.hoverBin !== null && this.current) {
      const bins = this.current.visibility.length;
      g.fillStyle = 'rgba(110,200,255,0.18)';
      g.fillRect(p.x0 + (this.hoverBin / bins) * pw, p.y0, pw / bins, ph);
    }
    if (this.rayBins && this.current) {
      const m = Math.max(1e-300, ...this.rayBins), bins = this.rayBins.length;
      g.fillStyle = 'rgba(120,255,160,0.55)';
      this.rayBins.forEach((v, i) => {
        const hh = (v / m) * ph * 0.3;
        g.fillRect(p.x0 + (i / bins) * pw + 1, p.y1 - hh, pw / bins - 2, hh);
      });
    }
    if (this.previous) steps(this.previous.visibility, 'rgba(255,190,90,0.5)', 1.5, [4, 3]);
    if (this.goal) steps(this.goal, '#ff6b8b', 2, [6, 3]);
    if (this.current) steps(this.current.visibility, '#6ec8ff', 2);
    g.fillStyle = '#9aa3b2';
    g.font = '11px sans-serif';
    g.textAlign = 'center';
    for (let k = 0; k <= 4; k++) g.fillText((k / 4).toFixed(2), p.x0 + (k / 4) * pw, h - 5);
    g.textAlign = 'right';
    g.fillText('M', p.x0 - 6, p.y0 + 10);
  }
}
