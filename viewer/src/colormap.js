// Colour maps (sRGB stops, linearly interpolated): viridis for magnitudes, a
// blue-white-red diverging map for signed fields.

const VIRIDIS = [
  [68, 1, 84], [72, 36, 117], [65, 68, 135], [53, 95, 141], [42, 120, 142],
  [33, 145, 140], [34, 168, 132], [68, 191, 112], [122, 209, 81], [189, 223, 38],
  [253, 231, 37],
];
const DIVERGING = [
  [33, 102, 172], [103, 169, 207], [209, 229, 240], [247, 247, 247],
  [253, 219, 199], [239, 138, 98], [178, 24, 43],
];

function sample(stops, x) {
  const u = Math.min(1, Math.max(0, Number.isFinite(x) ? x : 0)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(u));
  const f = u - i;
  const a = stops[i];
  const b = stops[i + 1];
  return [0, 1, 2].map((c) => (a[c] + f * (b[c] - a[c])) / 255);
}

export const colormaps = {
  viridis: (x) => sample(VIRIDIS, x),
  diverging: (x) => sample(DIVERGING, x),
};

/** CSS gradient of a map, for the colour bar. */
export function cssGradient(name) {
  const stops = name === 'diverging' ? DIVERGING : VIRIDIS;
  const parts = stops.map((c, i) => `rgb(${c.join(',')}) ${(100 * i) / (stops.length - 1)}%`);
  return `linear-gradient(to right, ${parts.join(', ')})`;
}
