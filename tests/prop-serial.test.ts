// Property tests of CageDeformer.fromBytes (through the real wasm core): bytes from toBytes
// with random bits flipped, cut at a random length, grown, spliced or replaced by random
// bytes are always refused with a typed SomiglianaError (bad-bytes, or version-mismatch when
// the flip falls in the version fields; never a wasm trap, a RangeError or a deformer), and the
// module stays healthy: the intact bytes still read back afterwards.
import fc from 'fast-check';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, SomiglianaError, init } from '../web/src/index.ts';
import type { Method } from '../web/src/index.ts';
import { CUBE, CUBE_FACES, SQUARE } from './helpers.ts';
import { params, seeded } from './prop-support.ts';

let cages: Cage[] = [];
let buffers: { cage: Cage; bytes: Uint8Array; what: string }[] = [];

beforeAll(async () => {
  await init();
  const c2 = Cage.polygon(SQUARE);
  const c3 = Cage.mesh(CUBE, CUBE_FACES);
  cages = [c2, c3];
  const methods: Method[] = ['somigliana', 'green', 'mvc'];
  for (const [cage, pts] of [[c2, [0.5, 0.5, 1.5, 0.7, 1, 1.2]], [c3, [0.5, 0.5, 0.5, 1.5, 0.7, 1.1]]] as const) {
    for (const method of methods) {
      for (const precision of ['f32', 'f64'] as const) {
        using d = CageDeformer.create(cage, pts, { method, precision });
        buffers.push({ cage, bytes: d.toBytes(), what: `${cage.dim}D ${method} ${precision}` });
      }
    }
  }
});
afterAll(() => {
  for (const c of cages) c.dispose();
  cages = [];
  buffers = [];
});

/** The error `fromBytes` threw (the test fails if it returned a deformer). */
function refusal(cage: Cage, bytes: Uint8Array): unknown {
  try {
    CageDeformer.fromBytes(cage, bytes).dispose();
  } catch (e) {
    return e;
  }
  return null;
}

function expectRefused(e: unknown, allowed: string[], label: string): void {
  expect(e, `${label}: accepted`).not.toBeNull();
  expect(e, `${label}: ${String(e)}`).toBeInstanceOf(SomiglianaError);
  expect(allowed, `${label}: ${(e as SomiglianaError).message}`).toContain((e as SomiglianaError).code);
  expect((e as Error).message).toMatch(/^CageDeformer\.fromBytes: /);
}

const pick = () => fc.nat({ max: 11 });

describe('fromBytes refuses damaged bytes', () => {
  it('random bit flips', () => {
    fc.assert(
      fc.property(pick(), fc.array(fc.tuple(fc.nat(), fc.integer({ min: 1, max: 255 })), { minLength: 1, maxLength: 6 }), (k, flips) => {
        const { cage, bytes, what } = buffers[k];
        const f = bytes.slice();
        const at = new Set<number>();
        for (const [pos, mask] of flips) {
          const i = pos % f.length;
          if (at.has(i)) continue; // two flips of one byte could cancel out
          at.add(i);
          f[i] ^= mask;
        }
        // A flip in the format or library version field (bytes 8–27) says so.
        const allowed = [...at].some((i) => i >= 8 && i < 28) ? ['bad-bytes', 'version-mismatch'] : ['bad-bytes'];
        expectRefused(refusal(cage, f), allowed, seeded(`${what}, bytes ${[...at].join(', ')} flipped`));
      }),
      params(300),
    );
  });

  it('cut, grown or spliced', () => {
    fc.assert(
      fc.property(pick(), fc.nat(), fc.uint8Array({ maxLength: 64 }), fc.constantFrom('cut', 'grow', 'splice'), (k, n, extra, how) => {
        const { cage, bytes, what } = buffers[k];
        let f: Uint8Array;
        if (how === 'cut') f = bytes.subarray(0, n % bytes.length);
        else if (how === 'grow') f = new Uint8Array([...bytes, ...(extra.length ? extra : [0])]);
        else {
          // A run of random bytes written over the middle of the buffer (the length stays).
          f = bytes.slice();
          const at = 28 + (n % (f.length - 28));
          f.set(extra.subarray(0, f.length - at), at);
          if (f.every((x, i) => x === bytes[i])) return;
        }
        expectRefused(refusal(cage, f), ['bad-bytes'], seeded(`${what}, ${how} (${n}, ${extra.length} bytes)`));
      }),
      params(300),
    );
  });

  it('random bytes, with or without the magic', () => {
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 400 }), fc.boolean(), fc.nat({ max: 1 }), (junk, magic, c) => {
        const f = magic ? new Uint8Array([...new TextEncoder().encode('SOMICOOR'), ...junk]) : junk;
        expectRefused(refusal(cages[c], f), ['bad-bytes', 'version-mismatch'], seeded(`${f.length} random bytes`));
      }),
      params(300),
    );
  });

  it('the intact bytes still read back after all that (no trap left the module broken)', () => {
    for (const { cage, bytes, what } of buffers) {
      using d = CageDeformer.fromBytes(cage, bytes);
      expect(d.toBytes(), what).toEqual(bytes);
    }
  });
});
