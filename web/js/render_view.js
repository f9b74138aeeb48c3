// The engine's rendering of the current view: orbit with the mouse, the linked-view overlay (where a hovered bin's
// samples are visible) and a click that asks for the bins along that pixel's ray.
export class RenderView {
  // onOrbit(view, final), onPick([x, y] in the overlay grid's pixels)
  constructor(canvas, onOrbit, onPick) {
    this.canvas = canvas;
    this.onOrbit = onOrbit;
    this.onPick = onPick;
    this.view = [0, 0];
    this.image = null;      // ImageBitmap of the latest rendering
    this.overlay = null;    // {width, height, bins, data: Float32Array}
    this.overlayBin = null;
    this.marker = null;
    this.drag = null;
    canvas.addEventListener('pointerdown', (e) => {
      canvas.setPointerCapture(e.pointerId);
      this.drag = { x: e.clientX, y: e.clientY, view: this.view.slice(), moved: false };
    });
    canvas.addEventListener('pointermove', (e) => {
      if (!this.drag) return;
      const dx = e.clientX - this.drag.x, dy = e.clientY - this.drag.y;
      if (Math.abs(dx) + Math.abs(dy) < 3 && !this.drag.moved) return;
      this.drag.moved = true;
      const yaw = ((this.drag.view[0] - dx * 0.5) % 360 + 360) % 360;
      const pitch = Math.max(-89, Math.min(89, this.drag.view[1] + dy * 0.5));
      this.view = [Math.round(yaw * 10) / 10, Math.round(pitch * 10) / 10];
      this.onOrbit(this.view, false);
    });
    canvas.addEventListener('pointerup', (e) => {
      const drag = this.drag;
      this.drag = null;
      if (!drag) return;
      if (drag.moved) { this.onOrbit(this.view, true); return; }
      const r = canvas.getBoundingClientRect();
      const u = (e.clientX - r.left) / r.width, v = (e.clientY - r.top) / r.height;
      this.marker = [u, v];
      this.onPick([u, v]);
      this.draw();
    });
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  async setImage(blob) {
    this.image = await createImageBitmap(blob);
    this.draw();
  }

  draw() {
    const c = this.canvas, w = c.clientWidth, h = c.clientHeight;
    if (!w || !h) return;
    c.width = w;
    c.height = h;
    const g = c.getContext('2d');
    g.fillStyle = '#000';
    g.fillRect(0, 0, w, h);
    if (this.image) g.drawImage(this.image, 0, 0, w, h);
    const o = this.overlay;
    if (o && this.overlayBin !== null && this.overlayBin < o.bins) {
      // The hovered bin's visibility per pixel, as a heat overlay scaled to its own maximum.
      const plane = o.width * o.height, base = this.overlayBin * plane;
      let max = 0;
      for (let i = 0; i < plane; i++) max = Math.max(max, o.data[base + i]);
      const img = new ImageData(o.width, o.height);
      for (let i = 0; i < plane; i++) {
        const t = max > 0 ? Math.sqrt(o.data[base + i] / max) : 0;
        img.data[4 * i] = 255;
        img.data[4 * i + 1] = 80 + 150 * t;
        img.data[4 * i + 2] = 40;
        img.data[4 * i + 3] = 230 * t;
      }
      const tmp = new OffscreenCanvas(o.width, o.height);
      tmp.getContext('2d').putImageData(img, 0, 0);
      g.imageSmoothingEnabled = true;
      g.drawImage(tmp, 0, 0, w, h);
    }
    if (this.marker) {
      g.strokeStyle = '#78ffa0';
      g.beginPath();
      g.arc(this.marker[0] * w, this.marker[1] * h, 6, 0, 2 * Math.PI);
      g.stroke();
    }
  }
}
