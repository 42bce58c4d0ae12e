// The contact point in the nozzle frame, drawn on a 2D canvas: the path over the
// last few time units before the current time (older parts fainter), the current
// point, axes with ticks, equal scales in x and y.

function niceStep(span, target) {
  const raw = span / Math.max(1, target);
  const p = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

export function fmt(x, step) {
  const digits = Math.max(0, Math.min(6, -Math.floor(Math.log10(step) + 1e-9)));
  return (Math.abs(x) < step * 1e-6 ? 0 : x).toFixed(digits);
}

export class Trajectory {
  constructor(canvas, record) {
    this.canvas = canvas;
    this.rec = record;
    // Equal scales; the box covers the second half of the record (a start's
    // transient may leave it), with a margin.
    const xs = [];
    for (let i = Math.floor(record.length / 2); i < record.length; i++) {
      xs.push(Math.max(Math.abs(record.x[i]), Math.abs(record.y[i])));
    }
    xs.sort((a, b) => a - b);
    const ext = xs.length ? xs[Math.floor(0.995 * (xs.length - 1))] : 0;
    this.ext = ext > 0 ? 1.25 * ext : 0.05;
  }

  /** Draw the samples `[i0, i1]` (inclusive), the current one last. */
  draw(i0, i1) {
    const cv = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = cv.clientWidth;
    const h = cv.clientHeight;
    if (cv.width !== Math.round(w * dpr) || cv.height !== Math.round(h * dpr)) {
      cv.width = Math.round(w * dpr);
      cv.height = Math.round(h * dpr);
    }
    const g = cv.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    const padL = 44;
    const padB = 34;
    const padT = 8;
    const side = Math.min(w - padL - 8, h - padB - padT);
    const x0 = padL;
    const y0 = padT;
    const e = this.ext;
    const X = (x) => x0 + ((x + e) / (2 * e)) * side;
    const Y = (y) => y0 + ((e - y) / (2 * e)) * side;
    g.fillStyle = '#fff';
    g.fillRect(x0, y0, side, side);
    const step = niceStep(2 * e, 4);
    g.font = '11px system-ui, sans-serif';
    g.fillStyle = '#444';
    g.strokeStyle = '#e3e5e8';
    g.lineWidth = 1;
    g.textAlign = 'center';
    for (let v = Math.ceil(-e / step) * step; v <= e + 1e-12; v += step) {
      g.beginPath();
      g.moveTo(X(v), y0);
      g.lineTo(X(v), y0 + side);
      g.moveTo(x0, Y(v));
      g.lineTo(x0 + side, Y(v));
      g.stroke();
      g.fillText(fmt(v, step), X(v), y0 + side + 13);
    }
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    for (let v = Math.ceil(-e / step) * step; v <= e + 1e-12; v += step) {
      g.fillText(fmt(v, step), x0 - 4, Y(v));
    }
    g.strokeStyle = '#888';
    g.strokeRect(x0, y0, side, side);
    g.textBaseline = 'alphabetic';
    g.textAlign = 'center';
    g.fillStyle = '#222';
    g.font = '12px system-ui, sans-serif';
    g.fillText('x̂  (direction of belt motion →)', x0 + side / 2, y0 + side + 28);
    g.fillText('ŷ', 10, y0 + side / 2);
    // Nozzle axis.
    g.strokeStyle = '#999';
    g.beginPath();
    g.moveTo(X(0) - 5, Y(0));
    g.lineTo(X(0) + 5, Y(0));
    g.moveTo(X(0), Y(0) - 5);
    g.lineTo(X(0), Y(0) + 5);
    g.stroke();
    const r = this.rec;
    if (i1 < 0 || i1 < i0) return;
    g.save();
    g.beginPath();
    g.rect(x0, y0, side, side);
    g.clip();
    const n = i1 - i0 + 1;
    const chunks = 8;
    g.lineWidth = 1.4;
    for (let c = 0; c < chunks; c++) {
      const a = i0 + Math.floor((c * n) / chunks);
      const b = Math.min(i1, i0 + Math.floor(((c + 1) * n) / chunks));
      if (b <= a) continue;
      g.strokeStyle = `rgba(30, 60, 140, ${0.15 + (0.85 * (c + 1)) / chunks})`;
      g.beginPath();
      g.moveTo(X(r.x[a]), Y(r.y[a]));
      for (let i = a + 1; i <= b; i++) g.lineTo(X(r.x[i]), Y(r.y[i]));
      g.stroke();
    }
    g.fillStyle = '#d62728';
    g.beginPath();
    g.arc(X(r.x[i1]), Y(r.y[i1]), 4, 0, 2 * Math.PI);
    g.fill();
    g.restore();
  }
}
