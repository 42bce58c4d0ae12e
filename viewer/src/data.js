// Decoding of the data `stitch view` embeds in the page: a JSON description
// (`#stitch-meta`) and one little-endian binary blob in base64 (`#stitch-bin`).
// The blob holds the contact record first (float64 columns, so that its
// 8-byte alignment is free), then every frame's float32 arrays; the offsets and
// lengths are in the description (see src/view/encode.rs).

function base64ToBytes(text) {
  const s = text.replace(/\s+/g, '');
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(s);
  const bin = atob(s);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/** Read the embedded run: `{meta, record, frames}` with typed-array views. */
export function loadEmbedded(doc) {
  const meta = JSON.parse(doc.getElementById('stitch-meta').textContent);
  const bytes = base64ToBytes(doc.getElementById('stitch-bin').textContent);
  if (bytes.length !== meta.bytes) {
    throw new Error(`embedded data has ${bytes.length} bytes, expected ${meta.bytes}`);
  }
  const buf = bytes.buffer;
  const f64 = (off, n) => new Float64Array(buf, off, n);
  const f32 = (off, n) => new Float32Array(buf, off, n);
  const record = {};
  const m = meta.record.samples;
  meta.record.columns.forEach((name, k) => {
    record[name] = f64(meta.record.offset + 8 * m * k, m);
  });
  record.length = m;
  const frames = meta.frames.map((fr) => {
    const out = { t: fr.t, h: fr.h, v: fr.v, n: fr.n, source: fr.source };
    out.pos = f32(fr.offset, 3 * fr.n);
    meta.fields.forEach((f, k) => {
      out[f.name] = f32(fr.offset + 4 * fr.n * (3 + k), fr.n);
    });
    return out;
  });
  return { meta, record, frames };
}

/** Index of the last sample with `t[i] <= time` (-1 if none). */
export function lastAtOrBefore(t, time) {
  let lo = 0;
  let hi = t.length - 1;
  if (hi < 0 || t[0] > time) return -1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (t[mid] <= time + 1e-9) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}
