// Property tests of the editor's URL state (web/demo/editor/state.ts):
// - encodeState / decodeState round-trip every valid state exactly;
// - any well-formed version-1 link with garbage fields decodes to a valid state whose every
//   field is either the link's (when valid) or the fallback's, clamped into range;
// - no string makes decodeState hang or throw anything but its readable error about an
//   unreadable link or an unknown version (a typed StateError with its code);
// - applyDelta / cageDelta invert each other and ignore indices out of range.
import fc from 'fast-check';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { applyDelta, cageDelta, decodeState, encodeState } from '../web/demo/editor/state.ts';
import type { EditorState } from '../web/demo/editor/state.ts';
import { BoundedModule, params, seeded } from './prop-support.ts';

const bounded = new BoundedModule(join(import.meta.dirname, '..', 'web', 'demo', 'editor', 'state.ts'));
beforeAll(() => bounded.load());
afterAll(() => bounded.close());

const METHODS = ['somigliana', 'green', 'mvc'] as const;
const BULGING = ['none', 'solid-angle', 'swept-volume'] as const;

const FALLBACK: EditorState = {
  model: 'horse',
  method: 'somigliana',
  compare: null,
  params: { nu: 0.3, blend: 0.5, bulging: 'swept-volume', sigma: 1 },
  cage: [],
  camera: null,
};

/** A finite double with −0 as +0 (JSON writes −0 as 0). */
const finite = (min = -1e9, max = 1e9) => fc.double({ noNaN: true, noDefaultInfinity: true, min, max }).map((x) => (x === 0 ? 0 : x));

const validState: fc.Arbitrary<EditorState> = fc.record({
  model: fc.oneof(fc.constantFrom('horse', 'bar', 'armadillo'), fc.string(), fc.string({ unit: 'grapheme' }).map((s) => `custom:${s}`)),
  method: fc.constantFrom(...METHODS),
  compare: fc.option(fc.constantFrom(...METHODS), { nil: null }),
  params: fc.record({ nu: finite(0, 0.49), blend: finite(0, 1), bulging: fc.constantFrom(...BULGING), sigma: finite(0, 1e6), rotations: fc.constantFrom('vertex' as const, 'point' as const) }),
  cage: fc.array(fc.tuple(fc.nat(100_000), finite(), finite(), finite()), { maxLength: 20 }),
  camera: fc.option(fc.tuple(finite(), finite(), finite(), finite(), finite(), finite()), { nil: null }),
  // The animation (pose library and keys) has its own round-trip test (tests/poselib.test.ts).
  anim: fc.constant(null),
});

function link(value: unknown): string {
  return Buffer.from(JSON.stringify(value), 'utf8').toString('base64url');
}

/** Checks that `s` is a state the editor can use. */
function expectValid(s: EditorState): void {
  expect(typeof s.model).toBe('string');
  expect(METHODS).toContain(s.method);
  expect(s.compare === null || METHODS.includes(s.compare)).toBe(true);
  expect(s.params.nu >= 0 && s.params.nu <= 0.49, seeded(`nu ${s.params.nu}`)).toBe(true);
  expect(s.params.blend >= 0 && s.params.blend <= 1, seeded(`blend ${s.params.blend}`)).toBe(true);
  expect(Number.isFinite(s.params.sigma) && s.params.sigma >= 0, seeded(`sigma ${s.params.sigma}`)).toBe(true);
  expect(BULGING).toContain(s.params.bulging);
  for (const e of s.cage) expect(e.length === 4 && e.every(Number.isFinite), seeded(`cage entry ${JSON.stringify(e)}`)).toBe(true);
  expect(s.camera === null || (s.camera.length === 6 && s.camera.every(Number.isFinite))).toBe(true);
}

/** decodeState's own errors: an unreadable link, or a version this editor does not read. */
const STATE_ERROR = {
  'bad-state': /^editor: the state in the link is not readable \(truncated or edited\?\); the editor opens the sample bar instead$/,
  'state-version': /^editor: the state in the link has version .*, this editor reads version 1; the editor opens the sample bar instead$/,
} as Record<string, RegExp>;

describe('editor URL state (fast-check)', () => {
  it('encode then decode gives the same state', () => {
    fc.assert(
      fc.property(validState, (s) => {
        const text = encodeState(s);
        expect(text).toMatch(/^[A-Za-z0-9_-]*$/); // safe in a URL fragment as is
        expect(decodeState(text, FALLBACK)).toEqual(s);
      }),
      params(400),
    );
  });

  it('a version-1 link with garbage fields decodes to the valid fields and the fallback for the rest', () => {
    const garbage = fc.oneof(fc.jsonValue(), fc.constantFrom(NaN, Infinity, -1, 2, 'somigliana', 'none', [1, 2, 3, 4]));
    const field = <T,>(valid: fc.Arbitrary<T>) => fc.option(fc.oneof(valid, garbage), { nil: undefined });
    const raw = fc.record({
      model: field(fc.string()),
      method: field(fc.constantFrom(...METHODS)),
      compare: field(fc.constantFrom(...METHODS)),
      params: field(fc.record({ nu: field(finite(-1, 2)), blend: field(finite(-1, 2)), bulging: field(fc.constantFrom(...BULGING)), sigma: field(finite(-5, 5)) })),
      cage: field(fc.array(fc.oneof(fc.tuple(fc.nat(), finite(), finite(), finite()), garbage), { maxLength: 6 })),
      camera: field(fc.oneof(fc.array(finite(), { minLength: 6, maxLength: 6 }), fc.array(fc.oneof(finite(), garbage), { maxLength: 8 }))),
    });
    fc.assert(
      fc.property(raw, (o) => {
        const s = decodeState(link({ v: 1, ...o }), FALLBACK);
        expectValid(s);
        const p = (o.params ?? {}) as Record<string, unknown>;
        expect(s.model).toBe(typeof o.model === 'string' ? o.model : FALLBACK.model);
        expect(s.method).toBe(METHODS.includes(o.method as never) ? o.method : FALLBACK.method);
        expect(s.compare).toBe(METHODS.includes(o.compare as never) ? o.compare : null);
        const num = (x: unknown, d: number) => (typeof x === 'number' && Number.isFinite(x) ? x : d);
        expect(s.params.nu).toBe(Math.min(0.49, Math.max(0, num(p.nu, FALLBACK.params.nu))));
        expect(s.params.blend).toBe(Math.min(1, Math.max(0, num(p.blend, FALLBACK.params.blend))));
        expect(s.params.sigma).toBe(Math.max(0, num(p.sigma, FALLBACK.params.sigma)));
        expect(s.params.bulging).toBe(BULGING.includes(p.bulging as never) ? p.bulging : FALLBACK.params.bulging);
        // Valid cage entries are kept in order, the others dropped.
        const entries = Array.isArray(o.cage) ? o.cage.filter((e) => Array.isArray(e) && e.length === 4 && e.every((x) => typeof x === 'number' && Number.isFinite(x))) : [];
        expect(s.cage).toEqual(entries);
      }),
      params(400),
    );
  });

  it('arbitrary strings: a state or its readable error, never a hang or another error', async () => {
    const text = fc.oneof(
      fc.string({ unit: 'binary', maxLength: 300 }),
      fc.base64String({ maxLength: 300 }).map((s) => s.replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '')),
      fc.jsonValue().map(link),
      fc.record({ v: fc.oneof(fc.constant(1), fc.jsonValue()) }, { requiredKeys: [] }).chain((head) => fc.dictionary(fc.string(), fc.jsonValue()).map((rest) => link({ ...rest, ...head }))),
      // A valid link, truncated or with characters changed.
      fc.tuple(validState, fc.nat(), fc.string({ maxLength: 3 })).map(([s, k, junk]) => {
        const t = encodeState(s);
        const at = k % (t.length + 1);
        return t.slice(0, at) + junk + t.slice(at + junk.length);
      }),
    );
    await fc.assert(
      fc.asyncProperty(text, async (t) => {
        const o = await bounded.call('decodeState', t, FALLBACK);
        if (o.kind === 'value') {
          expectValid(o.value as EditorState);
          return;
        }
        expect(o.ctor, seeded(`decodeState threw ${o.ctor}: ${o.message}`)).toBe('StateError');
        expect(Object.keys(STATE_ERROR), seeded(`decodeState threw code ${String(o.code)}`)).toContain(o.code);
        expect(o.message, seeded('decodeState threw a message of its own')).toMatch(STATE_ERROR[o.code as string]);
      }),
      params(800),
    );
  });

  it('cageDelta and applyDelta invert each other; out-of-range and non-integer indices are ignored', () => {
    const cage = fc.integer({ min: 1, max: 30 }).chain((n) => fc.array(finite(), { minLength: 3 * n, maxLength: 3 * n }));
    fc.assert(
      fc.property(cage, fc.array(fc.tuple(fc.nat(), finite(), finite(), finite()), { maxLength: 10 }), fc.array(fc.tuple(fc.oneof(fc.integer({ min: -50, max: -1 }), fc.integer({ min: 1000, max: 2000 }), fc.double({ min: 0.1, max: 5, noNaN: true }).filter((x) => !Number.isInteger(x))), finite(), finite(), finite()), { maxLength: 4 }), (restArr, moves, bad) => {
        const rest = Float64Array.from(restArr);
        const n = rest.length / 3;
        const moved = applyDelta(rest, moves.map(([i, x, y, z]) => [i % n, x, y, z]));
        // The delta of the moved cage reproduces it exactly, and lists only moved vertices.
        const delta = cageDelta(rest, moved);
        expect(Array.from(applyDelta(rest, delta))).toEqual(Array.from(moved));
        for (const [i] of delta) expect([0, 1, 2].some((k) => moved[3 * i + k] !== rest[3 * i + k])).toBe(true);
        expect(Array.from(applyDelta(rest, bad))).toEqual(Array.from(rest));
      }),
      params(300),
    );
  });
});
