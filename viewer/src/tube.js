// The thread as a tube around its centre-line, of the vertices' radii times an
// exaggeration factor, with per-vertex colours. Frames are carried along the
// centre-line by parallel transport so the surface does not twist between rings.
import * as THREE from 'three';

// Vertex colours are linear in three.js; the colour maps are sRGB (as the page's
// colour bar).
const toLinear = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);

export class Tube {
  constructor(maxVertices, sides = 16) {
    this.sides = sides;
    this.max = Math.max(2, maxVertices);
    const nv = this.max * sides;
    this.geometry = new THREE.BufferGeometry();
    this.position = new THREE.BufferAttribute(new Float32Array(3 * nv), 3);
    this.normal = new THREE.BufferAttribute(new Float32Array(3 * nv), 3);
    this.color = new THREE.BufferAttribute(new Float32Array(3 * nv), 3);
    for (const a of [this.position, this.normal, this.color]) a.setUsage(THREE.DynamicDrawUsage);
    this.geometry.setAttribute('position', this.position);
    this.geometry.setAttribute('normal', this.normal);
    this.geometry.setAttribute('color', this.color);
    const idx = new Uint32Array(6 * sides * (this.max - 1));
    let k = 0;
    for (let i = 0; i + 1 < this.max; i++) {
      for (let j = 0; j < sides; j++) {
        const a = i * sides + j;
        const b = i * sides + ((j + 1) % sides);
        const c = a + sides;
        const d = b + sides;
        idx.set([a, b, c, b, d, c], k);
        k += 6;
      }
    }
    this.geometry.setIndex(new THREE.BufferAttribute(idx, 1));
    this.geometry.setDrawRange(0, 0);
  }

  /** Lay the tube on `pos` (3n floats) with radii `rad` x `scale`, sRGB colours `rgb(i)`. */
  update(pos, rad, n, scale, rgb) {
    const m = Math.min(n, this.max);
    const S = this.sides;
    const P = this.position.array;
    const N = this.normal.array;
    const C = this.color.array;
    const t = new THREE.Vector3();
    const nrm = new THREE.Vector3();
    const bin = new THREE.Vector3();
    const tmp = new THREE.Vector3();
    const at = (i) => tmp.set(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    for (let i = 0; i < m; i++) {
      const lo = Math.max(0, i - 1);
      const hi = Math.min(m - 1, i + 1);
      t.set(pos[3 * hi] - pos[3 * lo], pos[3 * hi + 1] - pos[3 * lo + 1], pos[3 * hi + 2] - pos[3 * lo + 2]);
      if (t.lengthSq() < 1e-30) t.set(0, 0, -1);
      t.normalize();
      if (i === 0) {
        nrm.set(1, 0, 0);
        if (Math.abs(t.x) > 0.9) nrm.set(0, 1, 0);
      }
      nrm.addScaledVector(t, -nrm.dot(t));
      if (nrm.lengthSq() < 1e-20) {
        // The previous normal is along the tangent: take any perpendicular.
        nrm.set(Math.abs(t.x) < 0.9 ? 1 : 0, Math.abs(t.x) < 0.9 ? 0 : 1, 0);
        nrm.addScaledVector(t, -nrm.dot(t));
      }
      nrm.normalize();
      bin.crossVectors(t, nrm);
      const r = Math.max(0, rad[i]) * scale;
      const c = at(i);
      const [cr, cg, cb] = rgb(i).map(toLinear);
      for (let j = 0; j < S; j++) {
        const th = (2 * Math.PI * j) / S;
        const ca = Math.cos(th);
        const sa = Math.sin(th);
        const nx = ca * nrm.x + sa * bin.x;
        const ny = ca * nrm.y + sa * bin.y;
        const nz = ca * nrm.z + sa * bin.z;
        const o = 3 * (i * S + j);
        P[o] = c.x + r * nx;
        P[o + 1] = c.y + r * ny;
        P[o + 2] = c.z + r * nz;
        N[o] = nx;
        N[o + 1] = ny;
        N[o + 2] = nz;
        C[o] = cr;
        C[o + 1] = cg;
        C[o + 2] = cb;
      }
    }
    for (const a of [this.position, this.normal, this.color]) {
      a.clearUpdateRanges();
      a.addUpdateRange(0, 3 * m * S);
      a.needsUpdate = true;
    }
    this.geometry.setDrawRange(0, 6 * S * Math.max(0, m - 1));
  }
}
