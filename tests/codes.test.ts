// The codes that cross the wasm boundary are defined once, in Rust (wasm-core/src/codes.rs);
// web/src/codes.generated.ts is written from them by scripts/build.mjs. This fails when the
// file no longer matches the built core (a Rust code added or renamed without a rebuild, or
// the file edited by hand), and checks that the library uses the codes the core accepts.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
// @ts-expect-error: a plain ESM build script without type declarations
import { codesModule, readCodes } from '../scripts/build.mjs';
import { BULGING_CODE, CAGE_CODES, METHOD_CODE } from '../web/src/codes.generated.ts';
import { Cage, CageDeformer, CageError, SomiglianaError, init } from '../web/src/index.ts';

const root = join(import.meta.dirname, '..');

describe('codes shared with the wasm core', () => {
  it('web/src/codes.generated.ts is what the build writes from the core', async () => {
    const codes = await readCodes();
    const file = readFileSync(join(root, 'web', 'src', 'codes.generated.ts'), 'utf8');
    expect(file).toBe(codesModule(codes));
    expect(METHOD_CODE).toEqual(codes.method);
    expect(BULGING_CODE).toEqual(codes.bulging);
    expect(CAGE_CODES).toEqual(codes.cageErrors);
  });

  it('each method name reaches the core as its own method, and cage errors are told apart', async () => {
    await init();
    const square = Cage.polygon([0, 0, 2, 0, 2, 2, 0, 2]);
    // Stored numbers per point on a 4-vertex polygon: Somigliana 4 per vertex + 3 per edge,
    // Green 1 + 1, MVC 1 per vertex.
    const rowLength = { somigliana: 28, green: 8, mvc: 4 };
    for (const method of Object.keys(METHOD_CODE) as (keyof typeof METHOD_CODE)[]) {
      const d = CageDeformer.create(square, [1, 0.5], { method });
      expect(d.row(0).length, method).toBe(rowLength[method]);
      d.dispose();
    }
    const d = CageDeformer.create(square, [1, 0.5]);
    const bent = [0, 0, 2, 0, 2.5, 2.5, 0, 2];
    for (const bulging of Object.keys(BULGING_CODE) as (keyof typeof BULGING_CODE)[]) {
      expect(d.deform(bent, { bulging, sigma: 1 }).every(Number.isFinite), bulging).toBe(true);
    }
    expect(() => d.deform(bent, { bulging: 'bulge' as keyof typeof BULGING_CODE })).toThrow(/unknown bulging mode 'bulge'/);
    d.dispose();
    let err: unknown;
    try {
      Cage.polygon([0, 0, 1, 0, 2, 0]);
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(CageError);
    expect(CAGE_CODES).toContain((err as CageError).code);
    try {
      CageDeformer.create(square, [5, 5], { method: 'green' });
      expect.unreachable('a point outside must be refused');
    } catch (e) {
      expect(e).toBeInstanceOf(SomiglianaError);
      expect(e).not.toBeInstanceOf(CageError);
      expect((e as SomiglianaError).code).toBe('points-outside');
    }
  });
});
