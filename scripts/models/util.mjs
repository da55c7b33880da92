// Shared by the model generator's modules: its settings, the failure type, number formatting
// (coordinates are rounded to SIG_DIGITS significant digits before verification, so what is
// verified is bit-for-bit what is written) and the seeded random numbers.

export const GENERATOR = 'scripts/make-models.mjs';
export const LICENCE = 'MIT';
export const POSE_NAMES = ['bend', 'twist', 'bulge'];
export const MIN_DIST_FACTOR = 1e-3; // mesh-to-cage distance must exceed this x cage diameter
export const MAX_FOLDER_BYTES = 8 * 1024 * 1024;
export const SIG_DIGITS = 9;
export const DEG = Math.PI / 180;

export class CheckError extends Error {}

export function fail(msg) {
  throw new CheckError(msg);
}

// ---------------------------------------------------------------------------
// Number formatting.

export function fmt(x) {
  if (!Number.isFinite(x)) fail(`non-finite coordinate ${x}`);
  // toPrecision switches to exponent notation below 1e-6; such tiny values are
  // flushed to zero (all models are of unit size, so this is far below noise).
  if (Math.abs(x) < 1e-6) return '0';
  return x.toPrecision(SIG_DIGITS);
}

export function quantize(pos) {
  const q = new Float64Array(pos.length);
  for (let i = 0; i < pos.length; i++) q[i] = Number(fmt(pos[i]));
  return q;
}

export function significantDigits(token) {
  let t = token.replace(/^[+-]/, '');
  const e = t.search(/[eE]/);
  if (e >= 0) t = t.slice(0, e);
  t = t.replace('.', '').replace(/^0+/, '');
  return t.length;
}

// ---------------------------------------------------------------------------
// Seeded pseudo-random numbers (xorshift32), used only by the blob model.

export function seededRandom(seed) {
  let s = seed >>> 0 || 0x9e3779b9;
  return () => {
    s ^= s << 13;
    s >>>= 0;
    s ^= s >>> 17;
    s ^= s << 5;
    s >>>= 0;
    return s / 4294967296;
  };
}
