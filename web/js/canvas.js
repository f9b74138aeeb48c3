// Canvas drawing shared by the editor and the histograms.

// Sizes `canvas` to its CSS box at the device's pixel ratio and returns its cleared 2D context in CSS pixels,
// with the box's width and height; null while the canvas has no size (hidden).
export function prepareCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (!w || !h) return null;
  canvas.width = w * dpr;
  canvas.height = h * dpr;
  const g = canvas.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  return { g, w, h };
}
