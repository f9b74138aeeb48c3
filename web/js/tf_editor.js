// The TF editor: opacity points on a canvas (add, drag, delete, multi-select, arrow nudges) over a colour bar.
import { prepareCanvas } from './canvas.js';
import { clamp01, colorAt, sortPoints } from './tf_model.js';

const PAD = { left: 40, right: 10, top: 10, bottom: 26 };
const BAR = 14;  // colour bar height
const HIT = 7;   // pick radius in pixels

export class TfEditor {
  // onChange(tf, final): every change; final = the end of one user action (an undo step).
  constructor(canvas, onChange) {
    this.canvas = canvas;
    this.onChange = onChange;
    this.tf = { opacity: [[0, 0], [1, 1]], color: [] };
    this.selected = new Set();  // indices into tf.opacity
    this.alphaMax = 1;          // the opacity axis' top: zoom at low opacity
    this.ghost = null;          // another TF drawn faintly (the A/B comparison)
    this.drag = null;
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
    canvas.addEventListener('dblclick', (e) => this.doubleClick(e));
    canvas.addEventListener('keydown', (e) => this.key(e));
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  set(tf, keepSelection = false) {
    this.tf = sortPoints(JSON.parse(JSON.stringify(tf)));
    if (!keepSelection) this.selected.clear();
    for (const i of [...this.selected]) if (i >= this.tf.opacity.length) this.selected.delete(i);
    this.draw();
  }

  plot() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    return { x0: PAD.left, x1: w - PAD.right, y0: PAD.top, y1: h - PAD.bottom - BAR - 4 };
  }
  toPixel([x, a]) {
    const p = this.plot();
    return [p.x0 + x * (p.x1 - p.x0), p.y1 - Math.min(a / this.alphaMax, 1.05) * (p.y1 - p.y0)];
  }
  fromPixel(px, py) {
    const p = this.plot();
    return [clamp01((px - p.x0) / (p.x1 - p.x0)), clamp01(((p.y1 - py) / (p.y1 - p.y0)) * this.alphaMax)];
  }
  pick(px, py) {
    let best = -1, dist = HIT;
    this.tf.opacity.forEach((pt, i) => {
      const [qx, qy] = this.toPixel(pt);
      const d = Math.hypot(qx - px, qy - py);
      if (d <= dist) { best = i; dist = d; }
    });
    return best;
  }
  local(e) {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  emit(final) {
    this.draw();
    this.onChange(JSON.parse(JSON.stringify(this.tf)), final);
  }

  down(e) {
    this.canvas.focus();
    this.canvas.setPointerCapture(e.pointerId);
    const [px, py] = this.local(e);
    const hit = this.pick(px, py);
    if (e.shiftKey) {
      if (hit >= 0) {
        if (this.selected.has(hit)) this.selected.delete(hit); else this.selected.add(hit);
        this.draw();
        this.onSelect?.();
      } else {
        this.drag = { box: [px, py, px, py] };
      }
      return;
    }
    if (hit < 0) {
      // A new point on the click, selected and dragged.
      const pt = this.fromPixel(px, py);
      this.tf.opacity.push(pt);
      sortPoints(this.tf);
      const index = this.tf.opacity.indexOf(pt);
      this.selected = new Set([index]);
      this.drag = { start: [px, py], origin: new Map([[index, pt.slice()]]), moved: true };
      this.emit(false);
    } else {
      if (!this.selected.has(hit)) this.selected = new Set([hit]);
      this.drag = { start: [px, py], origin: new Map([...this.selected].map((i) => [i, this.tf.opacity[i].slice()])), moved: false };
      this.draw();
    }
    this.onSelect?.();
  }

  move(e) {
    const [px, py] = this.local(e);
    if (!this.drag) {
      this.canvas.style.cursor = this.pick(px, py) >= 0 ? 'grab' : 'crosshair';
      return;
    }
    if (this.drag.box) {
      this.drag.box[2] = px;
      this.drag.box[3] = py;
      this.draw();
      return;
    }
    const p = this.plot();
    const dx = (px - this.drag.start[0]) / (p.x1 - p.x0);
    const da = -((py - this.drag.start[1]) / (p.y1 - p.y0)) * this.alphaMax;
    for (const [i, [x, a]] of this.drag.origin) this.tf.opacity[i] = [clamp01(x + dx), clamp01(a + da)];
    this.drag.moved = true;
    this.keepOrder();
    this.emit(false);
  }

  up() {
    if (!this.drag) return;
    if (this.drag.box) {
      const [ax, ay, bx, by] = this.drag.box;
      this.tf.opacity.forEach((pt, i) => {
        const [qx, qy] = this.toPixel(pt);
        if (qx >= Math.min(ax, bx) && qx <= Math.max(ax, bx) && qy >= Math.min(ay, by) && qy <= Math.max(ay, by))
          this.selected.add(i);
      });
      this.drag = null;
      this.draw();
      this.onSelect?.();
      return;
    }
    const moved = this.drag.moved;
    this.drag = null;
    if (moved) this.emit(true);
  }

  doubleClick(e) {
    const [px, py] = this.local(e);
    const hit = this.pick(px, py);
    if (hit >= 0) {
      this.selected = new Set([hit]);
      this.deleteSelected();
    }
  }

  // Points keep their x order while dragged: a moved point stops at its neighbours.
  keepOrder() {
    const pts = this.tf.opacity;
    for (let i = 1; i < pts.length; i++)
      if (pts[i][0] < pts[i - 1][0]) {
        if (this.selected.has(i)) pts[i][0] = pts[i - 1][0];
        else pts[i - 1][0] = pts[i][0];
      }
  }

  deleteSelected() {
    if (!this.selected.size) return;
    const keep = this.tf.opacity.filter((_, i) => !this.selected.has(i));
    if (keep.length < 1) return;  // a TF keeps at least one point
    this.tf.opacity = keep;
    this.selected.clear();
    this.emit(true);
    this.onSelect?.();
  }

  // Arrow keys move the selection by 0.01 (Shift: 0.001, fine control at low opacity); Delete removes it.
  key(e) {
    if (e.key === 'Delete' || e.key === 'Backspace') {
      e.preventDefault();
      this.deleteSelected();
      return;
    }
    const step = e.shiftKey ? 0.001 : 0.01;
    const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step * this.alphaMax], ArrowDown: [0, -step * this.alphaMax] };
    if (!(e.key in moves) || !this.selected.size) return;
    e.preventDefault();
    const [dx, da] = moves[e.key];
    for (const i of this.selected) {
      const [x, a] = this.tf.opacity[i];
      this.tf.opacity[i] = [clamp01(x + dx), clamp01(a + da)];
    }
    this.keepOrder();
    this.emit(true);
    this.onSelect?.();
  }

  setPoint(i, x, a) {
    this.tf.opacity[i] = [clamp01(x), clamp01(a)];
    const pt = this.tf.opacity[i];
    sortPoints(this.tf);
    this.selected = new Set([this.tf.opacity.indexOf(pt)]);
    this.emit(true);
  }

  draw() {
    const canvas = prepareCanvas(this.canvas);
    if (!canvas) return;
    const { g } = canvas;
    const p = this.plot();
    g.fillStyle = '#15171c';
    g.fillRect(p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0);
    g.strokeStyle = '#333842';
    g.fillStyle = '#9aa3b2';
    g.font = '11px sans-serif';
    g.textAlign = 'right';
    for (let k = 0; k <= 4; k++) {
      const a = (k / 4) * this.alphaMax;
      const y = p.y1 - (k / 4) * (p.y1 - p.y0);
      g.beginPath(); g.moveTo(p.x0, y); g.lineTo(p.x1, y); g.stroke();
      g.fillText(a.toFixed(this.alphaMax < 0.1 ? 3 : 2), p.x0 - 4, y + 4);
    }
    // The colour bar: the TF's colour at full opacity.
    const barY = p.y1 + 4;
    for (let px = p.x0; px < p.x1; px++) {
      const [r, gg, b] = colorAt(this.tf, (px - p.x0) / (p.x1 - p.x0));
      g.fillStyle = `rgb(${r * 255},${gg * 255},${b * 255})`;
      g.fillRect(px, barY, 1, BAR);
    }
    g.fillStyle = '#cfd6e4';
    for (const [x] of this.tf.color) {
      const px = p.x0 + x * (p.x1 - p.x0);
      g.beginPath(); g.moveTo(px, barY + BAR); g.lineTo(px - 4, barY + BAR + 6); g.lineTo(px + 4, barY + BAR + 6); g.fill();
    }
    const polyline = (tf, style, width) => {
      g.strokeStyle = style;
      g.lineWidth = width;
      g.beginPath();
      const pts = tf.opacity;
      const first = this.toPixel([0, pts[0][1]]);
      g.moveTo(first[0], first[1]);
      for (const pt of pts) { const [x, y] = this.toPixel(pt); g.lineTo(x, y); }
      const last = this.toPixel([1, pts[pts.length - 1][1]]);
      g.lineTo(last[0], last[1]);
      g.stroke();
      g.lineWidth = 1;
    };
    g.save();
    g.beginPath(); g.rect(p.x0, p.y0 - 4, p.x1 - p.x0, p.y1 - p.y0 + 4); g.clip();
    if (this.ghost) polyline(this.ghost, 'rgba(255,190,90,0.55)', 1.5);
    polyline(this.tf, '#e8edf5', 2);
    this.tf.opacity.forEach((pt, i) => {
      const [x, y] = this.toPixel(pt);
      g.fillStyle = this.selected.has(i) ? '#ffb347' : '#e8edf5';
      g.beginPath(); g.arc(x, y, this.selected.has(i) ? 5.5 : 4, 0, 2 * Math.PI); g.fill();
    });
    g.restore();
    if (this.drag?.box) {
      const [ax, ay, bx, by] = this.drag.box;
      g.strokeStyle = '#ffb347';
      g.setLineDash([4, 3]);
      g.strokeRect(Math.min(ax, bx), Math.min(ay, by), Math.abs(bx - ax), Math.abs(by - ay));
      g.setLineDash([]);
    }
  }
}
