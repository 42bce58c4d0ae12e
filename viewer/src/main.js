// The page of `stitch view`: the thread of one run in 3D (a tube of its true
// radius coloured by a field), the nozzle, the belt with the trace laid so far
// and the contact point; a time slider with play/pause; the contact point's path
// in the nozzle frame. Coordinates are the simulation's (z up, the belt is the
// plane z = 0 moving along +x, the nozzle exit at (0, 0, H)), all dimensionless.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { loadEmbedded, lastAtOrBefore } from './data.js';
import { colormaps, cssGradient } from './colormap.js';
import { Tube } from './tube.js';
import { Trajectory } from './trajectory.js';
import { drawAxes, makeBelt, makeBeltArrow, makeContactMarker, makeNozzle, makeTrace } from './scene.js';

const $ = (id) => document.getElementById(id);

// Descriptions of the colour fields (the VTK point data of `stitch run`, plus
// the speed |u|): label, unit text, map, default scale.
const FIELD_INFO = {
  radius: { label: 'radius a', unit: 'L*', map: 'viridis', scale: 'log' },
  speed: { label: 'speed |u|', unit: 'U*', map: 'viridis', scale: 'lin' },
  spin: { label: 'spin velocity w', unit: '1/T*', map: 'diverging', scale: 'lin' },
  dissipation_total: { label: 'dissipation, total', unit: 'per unit length', map: 'viridis', scale: 'log' },
  dissipation_stretch: { label: 'dissipation, stretching', unit: 'per unit length', map: 'viridis', scale: 'log' },
  dissipation_bend: { label: 'dissipation, bending', unit: 'per unit length', map: 'viridis', scale: 'log' },
  dissipation_twist: { label: 'dissipation, twisting', unit: 'per unit length', map: 'viridis', scale: 'log' },
};
// A log scale spans at most this many decades below the maximum.
const LOG_DECADES = 4;
// Time over which the trace on the belt fades from dark to light.
const TRACE_FADE = 40;

class Viewer {
  constructor() {
    const { meta, record, frames } = loadEmbedded(document);
    this.meta = meta;
    this.rec = record;
    this.frames = frames;
    this.frame = -1;
    this.errors = [];
    this.field = meta.default_field || 'radius';
    this.exag = 1;
    this.playing = false;
    this.ranges = {};
    this.initScene();
    this.initUi();
    this.applyHash();
    this.setFrame(Math.min(this.frames.length - 1, this.startFrame ?? this.frames.length - 1));
    this.setView(this.startView || 'coil');
    this.ready = true;
  }

  // ---------- scene ----------
  initScene() {
    THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
    const view = $('view');
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xeef0f3);
    this.renderer.domElement.className = 'gl';
    view.prepend(this.renderer.domElement);
    this.scene = new THREE.Scene();
    // Perspective for the oblique views, orthographic for the side, front and top
    // projections (true shapes, as in the paper's figures).
    this.persp = new THREE.PerspectiveCamera(30, 1, 1e-4, 1e3);
    this.ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, 1e-4, 1e3);
    this.camera = this.persp;
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.controls.keys = {};
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(-1, -2, 3);
    this.scene.add(sun);

    const H = Math.max(...this.frames.map((f) => f.h), this.meta.height || 0);
    this.H = H > 0 ? H : 1;
    // Extent of the thread near the belt over all frames: frames the coil.
    this.bounds = this.computeBounds();

    // Thread.
    const maxN = Math.max(2, ...this.frames.map((f) => f.n));
    this.tube = new Tube(maxN, 18);
    this.tubeMesh = new THREE.Mesh(
      this.tube.geometry,
      new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.55, metalness: 0.0 }),
    );
    this.tubeMesh.frustumCulled = false;
    this.clipTop = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
    this.scene.add(this.tubeMesh);
    // A round end where the thread stops on the belt (the belt keeps only a few
    // landed vertices: docs/model.md §8 Belt).
    this.tubeEnd = new THREE.Mesh(new THREE.SphereGeometry(1, 18, 12), new THREE.MeshStandardMaterial({ roughness: 0.55 }));
    this.scene.add(this.tubeEnd);

    const b = this.bounds;
    this.nozzle = makeNozzle(this.meta.nozzle_diameter);
    this.scene.add(this.nozzle);
    const half = Math.max(4 * b.radius, 0.6 * this.H, 0.5);
    this.beltHalf = half;
    this.gridStep = niceGrid(b.radius);
    const belt = makeBelt(half, this.gridStep, this.H);
    this.grid = belt.grid;
    this.renderer.localClippingEnabled = true;
    this.scene.add(belt.plane, belt.grid);
    this.trace = makeTrace(this.rec, belt.clip, this.H);
    this.traceColor = this.trace.geometry.getAttribute('color');
    this.scene.add(this.trace);
    const marker = makeContactMarker(1.6 * b.contactRadius, this.meta.contact_height);
    this.contact = marker.group;
    this.contactRing = marker.ring;
    this.contactDot = marker.dot;
    this.scene.add(this.contact);
    if (this.frames.some((f) => f.v > 0) || this.rec.v.some((v) => v > 0)) {
      this.scene.add(makeBeltArrow(half));
    }

    const ro = new ResizeObserver(() => this.resize());
    ro.observe(view);
    this.resize();
  }

  computeBounds() {
    // Box of the contact points over the second half of the record and of the
    // last frame's vertices below a third of the height (the coil), without the
    // outer 1% on each side: the start's transient does not set the frame.
    const xs = [];
    const ys = [];
    const f = this.frames[this.frames.length - 1];
    const zcut = Math.max(f.h / 3, 1e-9);
    for (let i = 0; i < f.n; i++) {
      if (f.pos[3 * i + 2] <= zcut) {
        xs.push(f.pos[3 * i]);
        ys.push(f.pos[3 * i + 1]);
      }
    }
    for (let i = Math.floor(this.rec.length / 2); i < this.rec.length; i++) {
      xs.push(this.rec.x[i]);
      ys.push(this.rec.y[i]);
    }
    const q = (v, p) => v[Math.min(v.length - 1, Math.max(0, Math.round(p * (v.length - 1))))];
    xs.sort((u, w) => u - w);
    ys.sort((u, w) => u - w);
    let [xmin, xmax, ymin, ymax] = [-0.05, 0.05, -0.05, 0.05];
    if (xs.length) [xmin, xmax, ymin, ymax] = [q(xs, 0.01), q(xs, 0.99), q(ys, 0.01), q(ys, 0.99)];
    const radius = Math.max(0.5 * (xmax - xmin), 0.5 * (ymax - ymin), 0.02);
    // The thread's radius where it lands, in the last frame (the marker's size).
    const last = this.frames[this.frames.length - 1];
    let a = last && last.n ? last.radius[last.n - 1] : 0.01;
    a = Math.min(Math.max(a, 0.02 * radius), 0.3 * radius);
    // The coil's height: a few coil radii (the coil sits in the bottom of the thread).
    const zmax = Math.min(this.H, Math.max(4 * radius, 0.3 * this.H));
    return { cx: 0.5 * (xmin + xmax), cy: 0.5 * (ymin + ymax), radius, zmax, contactRadius: a };
  }

  resize() {
    const v = $('view');
    const w = Math.max(1, v.clientWidth);
    const h = Math.max(1, v.clientHeight);
    this.renderer.setSize(w, h, false);
    this.aspect = w / h;
    this.persp.aspect = this.aspect;
    this.persp.updateProjectionMatrix();
    this.fitOrtho();
    this.render();
  }

  // Half-height `orthoHalf` of the orthographic view, whatever the window's shape.
  fitOrtho() {
    const a = this.aspect || 1;
    const hh = this.orthoHalf || 1;
    const half = a >= this.orthoAspect ? hh : (hh * this.orthoAspect) / a;
    this.ortho.left = -half * a;
    this.ortho.right = half * a;
    this.ortho.top = half;
    this.ortho.bottom = -half;
    this.ortho.updateProjectionMatrix();
  }

  setView(name) {
    const b = this.bounds;
    const H = this.H;
    let target;
    let dir;
    let radius;
    let ortho = null;
    // In the top view the nozzle and the thread above the coil would hide the belt.
    this.tubeMesh.material.clippingPlanes = [];
    this.nozzle.visible = true;
    if (name === 'whole') {
      target = new THREE.Vector3(b.cx, b.cy, 0.5 * (H + 0.1));
      radius = 0.55 * (H + 0.15) + b.radius;
      dir = new THREE.Vector3(-0.55, -1, 0.35);
    } else if (name === 'top') {
      target = new THREE.Vector3(b.cx, b.cy, 0);
      dir = new THREE.Vector3(0, -1e-6, 1);
      ortho = { half: 1.5 * b.radius, width: 3 * b.radius };
      this.clipTop.constant = 0.25 * b.zmax;
      this.tubeMesh.material.clippingPlanes = [this.clipTop];
      this.nozzle.visible = false;
    } else if (name === 'side' || name === 'front') {
      const zTop = H + 0.2;
      target = new THREE.Vector3(b.cx, b.cy, 0.5 * zTop - 0.02);
      dir = name === 'side' ? new THREE.Vector3(0, -1, 0) : new THREE.Vector3(-1, 0, 0);
      ortho = { half: 0.55 * zTop, width: 0.6 * zTop };
    } else {
      target = new THREE.Vector3(b.cx, b.cy, 0.4 * b.zmax);
      radius = 0.9 * Math.max(b.zmax, 2 * b.radius);
      dir = new THREE.Vector3(-0.7, -1, 0.95);
      name = 'coil';
    }
    dir.normalize();
    if (ortho) {
      this.camera = this.ortho;
      this.orthoHalf = ortho.half;
      this.orthoAspect = ortho.width / ortho.half;
      this.ortho.zoom = 1;
      this.fitOrtho();
      const dist = 4 * (H + 1);
      this.ortho.position.copy(target).addScaledVector(dir, dist);
      this.ortho.near = 0.01 * dist;
      this.ortho.far = 10 * dist;
    } else {
      this.camera = this.persp;
      const fov = THREE.MathUtils.degToRad(this.persp.fov);
      const fit = Math.min(fov, 2 * Math.atan(Math.tan(fov / 2) * this.persp.aspect));
      const dist = radius / Math.sin(fit / 2);
      this.persp.position.copy(target).addScaledVector(dir, dist);
      this.persp.near = dist / 1000;
      this.persp.far = dist * 100;
    }
    this.camera.updateProjectionMatrix();
    this.controls.object = this.camera;
    this.controls.target.copy(target);
    this.controls.update();
    this.view = name;
    const note = $('view-note');
    note.textContent = name === 'top'
      ? `top view: nozzle hidden, thread cut above ẑ = ${sig(this.clipTop.constant)}`
      : '';
    note.style.display = note.textContent ? 'block' : 'none';
    for (const el of document.querySelectorAll('[data-view]')) el.classList.toggle('on', el.dataset.view === name);
    this.render();
  }

  // ---------- colours ----------
  range(field) {
    const key = `${field}:${this.scaleMode}:${this.rangeMode === 'frame' ? this.frame : this.rangeMode}`;
    if (this.ranges[key]) return this.ranges[key];
    let frames = this.frames;
    if (this.rangeMode === 'frame') frames = [this.frames[this.frame]];
    else if (this.rangeMode === 'late') frames = this.frames.slice(Math.floor(this.frames.length / 2));
    const vals = [];
    for (const f of frames) {
      const a = f[field];
      // Skip the nozzle's own vertex (0): it is inside the nozzle.
      for (let i = 1; i < f.n; i++) vals.push(a[i]);
    }
    vals.sort((p, q) => p - q);
    const q = (p) => (vals.length ? vals[Math.min(vals.length - 1, Math.floor(p * (vals.length - 1)))] : 0);
    let lo;
    let hi;
    const info = FIELD_INFO[field] || {};
    if (info.map === 'diverging') {
      const m = Math.max(Math.abs(q(0.01)), Math.abs(q(0.99)), 1e-12);
      lo = -m;
      hi = m;
    } else if (this.scaleMode === 'log') {
      hi = Math.max(q(1), 1e-300);
      lo = Math.max(q(0.01), hi * 10 ** -LOG_DECADES, 1e-300);
      lo = Math.log10(lo);
      hi = Math.log10(hi);
      if (hi - lo < 1e-6) lo = hi - 1;
    } else {
      lo = q(0.01);
      hi = q(0.99);
      if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
        lo -= 0.5;
        hi += 0.5;
      }
    }
    this.ranges[key] = { lo, hi };
    return this.ranges[key];
  }

  colorFn(f) {
    const info = FIELD_INFO[this.field] || { map: 'viridis' };
    const map = colormaps[info.map] || colormaps.viridis;
    const { lo, hi } = this.range(this.field);
    const a = f[this.field];
    const log = this.scaleMode === 'log' && info.map !== 'diverging';
    return (i) => {
      let v = a[i];
      if (log) v = Math.log10(Math.max(v, 1e-300));
      return map((v - lo) / (hi - lo));
    };
  }

  updateColorbar() {
    const info = FIELD_INFO[this.field] || { map: 'viridis', label: this.field, unit: '' };
    const { lo, hi } = this.range(this.field);
    const log = this.scaleMode === 'log' && info.map !== 'diverging';
    $('colorbar').style.background = cssGradient(info.map);
    const show = (v) => sig(log ? 10 ** v : v);
    $('cmin').textContent = (log ? '≤ ' : '') + show(lo);
    $('cmid').textContent = show(0.5 * (lo + hi));
    $('cmax').textContent = show(hi);
    const what = { frame: 'this frame', all: 'all frames', late: 'the second half of the frames' }[this.rangeMode];
    $('colorbar-name').textContent = `${info.label} (${info.unit})${log ? ', log scale' : ''}; range over ${what}`;
  }

  // ---------- frames ----------
  setFrame(k) {
    if (!this.frames.length) return;
    k = Math.max(0, Math.min(this.frames.length - 1, k | 0));
    this.frame = k;
    const f = this.frames[k];
    $('slider').value = String(k);
    const rgb = this.colorFn(f);
    this.tube.update(f.pos, f.radius, f.n, this.exag, rgb);
    if (f.n > 0) {
      const e = f.n - 1;
      this.tubeEnd.position.set(f.pos[3 * e], f.pos[3 * e + 1], f.pos[3 * e + 2]);
      this.tubeEnd.scale.setScalar(Math.max(1e-9, this.exag * f.radius[e]));
      this.tubeEnd.material.color.setRGB(...rgb(e), THREE.SRGBColorSpace);
    }
    this.updateColorbar();
    const H = f.h;
    this.nozzle.position.set(f.n > 1 ? f.pos[3] : 0, f.n > 1 ? f.pos[4] : 0, H);
    // Trace and contact point at the frame's time.
    const i = lastAtOrBefore(this.rec.t, f.t);
    this.contactIndex = i;
    const recNow = i >= 0 && Math.abs(this.rec.t[i] - f.t) < 2 * this.meta.record.dt + 1e-9;
    if (i >= 0) {
      const s = this.rec.s[i];
      // Samples still on the visible belt: s(now) - s_i < 3 half-widths downstream.
      let i0 = 0;
      const reach = 3 * this.beltHalf;
      if (s - this.rec.s[0] > reach) {
        let lo = 0;
        let hi = i;
        while (lo < hi) {
          const mid = (lo + hi) >> 1;
          if (s - this.rec.s[mid] > reach) lo = mid + 1;
          else hi = mid;
        }
        i0 = lo;
      }
      this.trace.geometry.setDrawRange(i0, i - i0 + 1);
      this.colorTrace(i0, i);
      this.trace.position.x = s;
      this.grid.position.x = s - Math.floor(s / this.gridStep) * this.gridStep;
    } else {
      this.trace.geometry.setDrawRange(0, 0);
      this.grid.position.x = 0;
    }
    this.contact.visible = $('show-contact').checked && recNow;
    if (recNow) this.contact.position.set(this.rec.x[i], this.rec.y[i], 0);
    this.contactRing.scale.set(this.exag, this.exag, 1);
    this.contactDot.scale.setScalar(this.exag);
    this.trace.visible = $('show-trace').checked;
    this.grid.visible = $('show-grid').checked;
    this.updateReadout(f, recNow ? i : -1);
    this.drawTrajectory();
    this.render();
  }

  // The trace darkest where it was just laid, lighter with age (over TRACE_FADE
  // time units), so that a pile laid on a slow belt shows its last turns.
  colorTrace(i0, i1) {
    const C = this.traceColor.array;
    const t = this.rec.t;
    const now = t[i1];
    const dark = [0.09, 0.15, 0.3];
    const light = [0.55, 0.6, 0.68];
    for (let i = i0; i <= i1; i++) {
      const w = Math.min(1, (now - t[i]) / TRACE_FADE);
      for (let c = 0; c < 3; c++) C[3 * i + c] = dark[c] + w * (light[c] - dark[c]);
    }
    this.traceColor.clearUpdateRanges();
    this.traceColor.addUpdateRange(3 * i0, 3 * (i1 - i0 + 1));
    this.traceColor.needsUpdate = true;
  }

  updateReadout(f, i) {
    const v = i >= 0 ? this.rec.v[i] : f.v;
    const lines = [`t̂ = ${f.t.toFixed(2)}`, `Ĥ = ${f.h.toFixed(4)}`, `V̂ = ${v.toFixed(4)}`];
    if (i >= 0) lines.push(`contact (x̂, ŷ) = (${this.rec.x[i].toFixed(4)}, ${this.rec.y[i].toFixed(4)})`);
    else lines.push('contact: none recorded at this time');
    $('readout').textContent = lines.join('\n');
    const n = this.frames.length;
    $('frame-label').textContent = `frame ${this.frame + 1}/${n} · t̂ = ${f.t.toFixed(1)}`;
  }

  drawTrajectory() {
    const f = this.frames[this.frame];
    const i1 = this.contactIndex;
    const trail = Number($('trail').value);
    const i0 = Math.max(0, lastAtOrBefore(this.rec.t, f.t - trail) + 1);
    this.traj.draw(i0, i1);
  }

  render() {
    if (!this.renderer) return;
    this.renderer.render(this.scene, this.camera);
    drawAxes($('axes'), this.camera);
  }

  // ---------- UI ----------
  initUi() {
    const m = this.meta;
    $('source').textContent = `${m.source_kind}: ${m.source} · ${this.frames.length} frames, ` +
      `${this.rec.length} contact samples · stitch ${m.stitch_version}`;
    const rows = [];
    if (m.groups) {
      rows.push(['Π₁', sig(m.groups.pi1)], ['Π₂', sig(m.groups.pi2)], ['Π₃', sig(m.groups.pi3)]);
    }
    rows.push(['nozzle d̂', sig(m.nozzle_diameter)]);
    if (m.coil_omega) rows.push(["Ω̂ coil (summary)", sig(m.coil_omega)]);
    for (const [k, v] of m.extra || []) rows.push([k, v]);
    $('params').innerHTML = rows.map(([k, v]) => `<tr><td>${esc(k)}</td><td>${esc(String(v))}</td></tr>`).join('');
    $('units').textContent = 'All quantities are dimensionless (ρ = ν = g = 1): lengths in L* = (ν²/g)^1/3, ' +
      'times in T* = (ν/g²)^1/3, velocities in U* = (νg)^1/3. The belt is the plane ẑ = 0 moving along +x̂; ' +
      `the contact point is where the thread first comes down to ẑ = ${m.contact_height}. ` +
      `Belt grid spacing: ${this.gridStep}.`;
    $('notes').textContent = (m.notes || []).map((n) => `Note: ${n}.`).join(' ');
    $('credits').textContent = `Rendered with three.js ${m.three_version} (MIT licence, in this file).`;

    const sel = $('field');
    for (const f of m.fields) {
      const o = document.createElement('option');
      o.value = f.name;
      o.textContent = (FIELD_INFO[f.name] || { label: f.name }).label;
      sel.append(o);
    }
    sel.value = this.field;
    this.scaleMode = (FIELD_INFO[this.field] || {}).scale || 'lin';
    $('scale').value = this.scaleMode;
    this.rangeMode = 'late';
    sel.addEventListener('change', () => {
      this.field = sel.value;
      this.scaleMode = (FIELD_INFO[this.field] || {}).scale || 'lin';
      $('scale').value = this.scaleMode;
      this.setFrame(this.frame);
    });
    $('scale').addEventListener('change', () => {
      this.scaleMode = $('scale').value;
      this.setFrame(this.frame);
    });
    $('range').addEventListener('change', () => {
      this.rangeMode = $('range').value;
      this.setFrame(this.frame);
    });
    $('exag').addEventListener('change', () => this.setExaggeration(Number($('exag').value)));
    const slider = $('slider');
    slider.max = String(Math.max(0, this.frames.length - 1));
    slider.addEventListener('input', () => this.setFrame(Number(slider.value)));
    $('play').addEventListener('click', () => this.togglePlay());
    for (const id of ['show-trace', 'show-contact', 'show-grid']) {
      $(id).addEventListener('change', () => this.setFrame(this.frame));
    }
    $('trail').addEventListener('change', () => this.drawTrajectory());
    for (const b of document.querySelectorAll('[data-view]')) {
      b.addEventListener('click', () => this.setView(b.dataset.view));
    }
    window.addEventListener('keydown', (e) => {
      if (e.target instanceof HTMLSelectElement || e.target instanceof HTMLInputElement && e.target.type !== 'range') return;
      if (e.key === ' ') {
        e.preventDefault();
        this.togglePlay();
      } else if (e.key === 'ArrowRight' && e.target !== slider) {
        this.setFrame(this.frame + 1);
      } else if (e.key === 'ArrowLeft' && e.target !== slider) {
        this.setFrame(this.frame - 1);
      }
    });
    this.traj = new Trajectory($('traj'), this.rec);
    new ResizeObserver(() => this.drawTrajectory()).observe($('traj'));
  }

  setExaggeration(x) {
    this.exag = x > 0 ? x : 1;
    $('exag').value = String(this.exag);
    const w = $('scale-warning');
    w.style.display = this.exag === 1 ? 'none' : 'block';
    w.textContent = `thread radius exaggerated ×${this.exag} (not to scale)`;
    this.setFrame(this.frame);
  }

  togglePlay() {
    this.playing = !this.playing;
    $('play').textContent = this.playing ? '⏸ Pause' : '▶ Play';
    if (!this.playing) return;
    if (this.frame >= this.frames.length - 1) this.setFrame(0);
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const dt = 1000 / Number($('fps').value);
      if (now - last >= dt) {
        last = now;
        if (this.frame >= this.frames.length - 1) {
          this.togglePlay();
          return;
        }
        this.setFrame(this.frame + 1);
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  // URL fragment: #frame=K&field=NAME&exag=X&view=NAME (for links and screenshots).
  applyHash() {
    const p = new URLSearchParams(location.hash.replace(/^#/, ''));
    if (p.has('frame')) this.startFrame = Number(p.get('frame'));
    if (p.has('field') && this.meta.fields.some((f) => f.name === p.get('field'))) {
      this.field = p.get('field');
      $('field').value = this.field;
      this.scaleMode = (FIELD_INFO[this.field] || {}).scale || 'lin';
      $('scale').value = this.scaleMode;
    }
    if (p.has('exag')) {
      const x = Number(p.get('exag'));
      if (x > 0) {
        if (![...$('exag').options].some((o) => Number(o.value) === x)) {
          const o = document.createElement('option');
          o.value = String(x);
          o.textContent = `×${x}`;
          $('exag').append(o);
        }
        this.exag = x;
        this.setExaggeration(x);
      }
    }
    if (p.has('view')) this.startView = p.get('view');
  }

  // ---------- test hooks ----------
  /**
   * The current frame's vertices on the screen: `[x, y, i, r]`, CSS pixels in the
   * page, vertex index, and the tube's radius in pixels there (vertices off the
   * screen are left out).
   */
  projectedThread() {
    const f = this.frames[this.frame];
    const rect = this.renderer.domElement.getBoundingClientRect();
    const out = [];
    const v = new THREE.Vector3();
    const dir = new THREE.Vector3();
    this.camera.getWorldDirection(dir);
    const cam = this.camera;
    const k = cam.isPerspectiveCamera
      ? rect.height / 2 / Math.tan(THREE.MathUtils.degToRad(cam.fov) / 2)
      : (rect.height * cam.zoom) / (cam.top - cam.bottom);
    for (let i = 0; i < f.n; i++) {
      v.set(f.pos[3 * i], f.pos[3 * i + 1], f.pos[3 * i + 2]);
      const depth = v.clone().sub(this.camera.position).dot(dir);
      v.project(this.camera);
      if (Math.abs(v.x) > 1 || Math.abs(v.y) > 1 || v.z > 1 || depth <= 0) continue;
      const r = (this.exag * f.radius[i] * k) / (cam.isPerspectiveCamera ? depth : 1);
      out.push([rect.left + ((v.x + 1) / 2) * rect.width, rect.top + ((1 - v.y) / 2) * rect.height, i, r]);
    }
    return out;
  }

  /** Show or hide the thread (tests compare the two pictures). */
  setThreadVisible(on) {
    this.tubeMesh.visible = on;
    this.tubeEnd.visible = on;
    this.render();
  }
}

function niceGrid(r) {
  const raw = r / 2;
  const p = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return Number((m * p).toPrecision(2));
  return 10 * p;
}

function sig(x) {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e-3 && a < 1e5) return String(Number(x.toPrecision(4)));
  return x.toExponential(2);
}

function esc(s) {
  return s.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
}

function fail(e) {
  const box = $('error');
  box.style.display = 'block';
  box.textContent = `The viewer could not start: ${e && e.message ? e.message : e}`;
  console.error(e);
}

try {
  window.stitchViewer = new Viewer();
} catch (e) {
  fail(e);
}
