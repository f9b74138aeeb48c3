// The TF being edited (vishist JSON: normalised x, opacity points, colour points) and its undo history.

export function normalise(tf) {
  const opacity = (tf.opacity || [[0, 0], [1, 1]]).map(([x, a]) => [x, a]);
  const color = (tf.color || []).map(([x, r, g, b]) => [x, r, g, b]);
  return { opacity, color };
}

export function sortPoints(tf) {
  tf.opacity.sort((p, q) => p[0] - q[0]);
  tf.color.sort((p, q) => p[0] - q[0]);
  return tf;
}

export function clamp01(v) {
  return Math.min(1, Math.max(0, v));
}

// Opacity at x, linear between points, the end values beyond them.
export function alphaAt(tf, x) {
  const p = tf.opacity;
  if (!p.length) return 0;
  if (x <= p[0][0]) return p[0][1];
  for (let i = 1; i < p.length; i++)
    if (x <= p[i][0]) {
      const [x0, a0] = p[i - 1], [x1, a1] = p[i];
      return x1 === x0 ? a1 : a0 + (a1 - a0) * (x - x0) / (x1 - x0);
    }
  return p[p.length - 1][1];
}

export function colorAt(tf, x) {
  const p = tf.color;
  if (!p.length) return [1, 1, 1];
  if (x <= p[0][0]) return p[0].slice(1);
  for (let i = 1; i < p.length; i++)
    if (x <= p[i][0]) {
      const t = p[i][0] === p[i - 1][0] ? 1 : (x - p[i - 1][0]) / (p[i][0] - p[i - 1][0]);
      return [1, 2, 3].map((c) => p[i - 1][c] + t * (p[i][c] - p[i - 1][c]));
    }
  return p[p.length - 1].slice(1);
}

export const presets = {
  ramp: { opacity: [[0, 0], [1, 1]] },
  'inverse ramp': { opacity: [[0, 1], [1, 0]] },
  'high values': { opacity: [[0, 0], [0.5, 0], [0.6, 0.6], [1, 0.9]] },
  'peak at 0.3': { opacity: [[0, 0], [0.2, 0], [0.3, 0.8], [0.4, 0], [1, 0]] },
  'two peaks': { opacity: [[0, 0], [0.25, 0], [0.3, 0.3], [0.35, 0], [0.65, 0], [0.7, 0.9], [0.75, 0], [1, 0]] },
  'low opacity': { opacity: [[0, 0], [0.1, 0], [1, 0.05]] },
};

// Undo/redo over snapshots; `commit` records the state after one user action (a drag is one step).
export class History {
  constructor(initial) {
    this.states = [JSON.stringify(initial)];
    this.at = 0;
  }
  current() { return JSON.parse(this.states[this.at]); }
  commit(tf) {
    const s = JSON.stringify(tf);
    if (s === this.states[this.at]) return false;
    this.states.splice(this.at + 1);
    this.states.push(s);
    this.at++;
    return true;
  }
  canUndo() { return this.at > 0; }
  canRedo() { return this.at + 1 < this.states.length; }
  undo() { if (this.canUndo()) this.at--; return this.current(); }
  redo() { if (this.canRedo()) this.at++; return this.current(); }
}
