// The fixed parts of the scene: nozzle, belt with its grid, the trace on the belt,
// the contact-point marker, the belt's direction, and the axes triad. Coordinates
// are the simulation's (z up, belt z = 0 moving along +x), dimensionless.
import * as THREE from 'three';

/** The nozzle: a tube of inner diameter `d` rising from its exit (the origin). */
export function makeNozzle(d) {
  const len = Math.max(0.15, 1.5 * d);
  const prof = [
    new THREE.Vector2(0.5 * d, 0),
    new THREE.Vector2(0.5 * d * 1.45, 0),
    new THREE.Vector2(0.5 * d * 1.45, len),
    new THREE.Vector2(0.5 * d, len),
    new THREE.Vector2(0.5 * d, 0),
  ];
  const lathe = new THREE.LatheGeometry(prof, 48);
  lathe.rotateX(Math.PI / 2);
  return new THREE.Mesh(
    lathe,
    new THREE.MeshStandardMaterial({ color: 0xb9c1ca, roughness: 0.45, metalness: 0.15, side: THREE.DoubleSide }),
  );
}

/**
 * The belt, x in [-half, 3 half] and y in [-half, half], and a grid of spacing
 * `step` to be carried along x by the belt's displacement modulo `step`; `clip`
 * keeps what moves with the belt on it.
 */
export function makeBelt(half, step, height) {
  const plane = new THREE.Mesh(
    new THREE.PlaneGeometry(4 * half, 2 * half),
    new THREE.MeshStandardMaterial({ color: 0xd2d6dc, roughness: 0.95, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }),
  );
  plane.position.set(half, 0, 0);
  const gl = [];
  const nx = Math.ceil((4 * half) / step) + 2;
  const ny = Math.floor(half / step);
  for (let k = -1; k <= nx; k++) {
    const x = -half + k * step;
    gl.push(x, -half, 0, x, half, 0);
  }
  for (let k = -ny; k <= ny; k++) {
    const y = k * step;
    gl.push(-half - step, y, 0, 3 * half + step, y, 0);
  }
  const geom = new THREE.BufferGeometry();
  geom.setAttribute('position', new THREE.Float32BufferAttribute(gl, 3));
  const grid = new THREE.LineSegments(geom, new THREE.LineBasicMaterial({ color: 0xaeb4bc }));
  grid.position.z = 1e-5 * height;
  const clip = [
    new THREE.Plane(new THREE.Vector3(1, 0, 0), half),
    new THREE.Plane(new THREE.Vector3(-1, 0, 0), 3 * half),
  ];
  grid.material.clippingPlanes = clip;
  return { plane, grid, clip };
}

/**
 * The trace on the belt: the record's contact points in belt coordinates
 * (x - s, y), s the belt's displacement, as a line to be carried by s(t), with a
 * colour attribute (written by the viewer as the trace ages).
 */
export function makeTrace(rec, clip, height) {
  const m = rec.length;
  const tp = new Float32Array(3 * Math.max(1, m));
  for (let i = 0; i < m; i++) {
    tp[3 * i] = rec.x[i] - rec.s[i];
    tp[3 * i + 1] = rec.y[i];
  }
  const geom = new THREE.BufferGeometry();
  geom.setAttribute('position', new THREE.BufferAttribute(tp, 3));
  const color = new THREE.BufferAttribute(new Float32Array(3 * Math.max(1, m)), 3);
  color.setUsage(THREE.DynamicDrawUsage);
  geom.setAttribute('color', color);
  geom.setDrawRange(0, 0);
  const trace = new THREE.Line(geom, new THREE.LineBasicMaterial({ vertexColors: true }));
  trace.frustumCulled = false;
  trace.position.z = 2e-5 * height;
  trace.material.clippingPlanes = clip;
  return trace;
}

/** The contact point: a red ring of radius `r` on the belt and a dot at z_c, drawn on top. */
export function makeContactMarker(r, zc) {
  const group = new THREE.Group();
  const ring = new THREE.Mesh(
    new THREE.RingGeometry(r, 1.2 * r, 48),
    new THREE.MeshBasicMaterial({ color: 0xd62728, depthTest: false, transparent: true, opacity: 0.95 }),
  );
  ring.renderOrder = 10;
  const dot = new THREE.Mesh(
    new THREE.SphereGeometry(0.25 * r, 16, 12),
    new THREE.MeshBasicMaterial({ color: 0xd62728, depthTest: false }),
  );
  dot.renderOrder = 11;
  dot.position.z = zc;
  group.add(ring, dot);
  return { group, ring, dot };
}

/** An arrow along +x at the belt's upstream corner: the direction of its motion. */
export function makeBeltArrow(half) {
  return new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(-0.9 * half, -0.85 * half, 1e-4),
    0.5 * half, 0x3b4656, 0.12 * half, 0.06 * half);
}

/** The axes x, y, z as the camera sees them, on a 96-pixel canvas. */
export function drawAxes(cv, camera) {
  const dpr = window.devicePixelRatio || 1;
  if (cv.width !== 96 * dpr) {
    cv.width = 96 * dpr;
    cv.height = 96 * dpr;
  }
  const g = cv.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, 96, 96);
  const q = camera.quaternion.clone().invert();
  const axes = [
    ['x̂', new THREE.Vector3(1, 0, 0), '#c0392b'],
    ['ŷ', new THREE.Vector3(0, 1, 0), '#27864a'],
    ['ẑ', new THREE.Vector3(0, 0, 1), '#2456a6'],
  ].map(([l, v, c]) => [l, v.applyQuaternion(q), c]);
  axes.sort((a, b) => a[1].z - b[1].z);
  g.font = '600 13px system-ui, "DejaVu Sans", sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.lineWidth = 2.5;
  for (const [label, v, color] of axes) {
    g.strokeStyle = color;
    g.fillStyle = color;
    g.beginPath();
    g.moveTo(48, 48);
    g.lineTo(48 + 30 * v.x, 48 - 30 * v.y);
    g.stroke();
    g.fillText(label, 48 + 40 * v.x, 48 - 40 * v.y);
  }
}
