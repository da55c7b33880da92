// The automatic cage: the library's `generateCage` wraps a mesh in a closed cage of about the
// asked face count, `offset` (a fraction of the mesh's bounding-box diagonal) away from it. Its
// progress shows in the progress panel, whose cancel button aborts it.
import * as library from '../../src/index.ts';
import { SomiglianaError } from '../../src/index.ts';
import type { MeshArrays } from './io.ts';
import { ui } from './page.ts';

export interface AutoCageOptions {
  faces: number;
  offset: number;
}

interface GenerateOptions extends AutoCageOptions {
  onProgress?: (done: number) => void;
  signal?: AbortSignal;
}
type Generate = (positions: Float64Array, indices: Uint32Array, options: GenerateOptions) => Promise<{ positions: ArrayLike<number>; faces?: ArrayLike<number>; indices?: ArrayLike<number> }>;

/** The library's `generateCage`, where the library exports it. */
const generate = (library as Record<string, unknown>).generateCage as Generate | undefined;

/** True when the automatic cage can be offered. */
export const hasAutoCage = typeof generate === 'function';

/** Face-count and offset ranges of the sliders. */
export const AUTO_DEFAULTS: AutoCageOptions = { faces: 200, offset: 0.02 };
export const FACE_RANGE = { min: 50, max: 2000, step: 10 };
export const OFFSET_RANGE = { min: 0, max: 0.1, step: 0.005 };

/** An automatic cage for `mesh`, with progress; rejects with code `cancelled` when cancelled. */
export async function autoCage(mesh: MeshArrays, name: string, options: AutoCageOptions): Promise<MeshArrays> {
  if (!generate) throw new SomiglianaError('unsupported', 'this build of the library has no generateCage');
  const abort = new AbortController();
  const cancel = (): void => abort.abort();
  ui.progressCancel.addEventListener('click', cancel);
  const show = (done: number): void => {
    ui.progressBar.value = done;
    ui.progressText.textContent = `automatic cage for ${name} (${options.faces} faces, offset ${options.offset}): ${Math.round(100 * done)} %`;
  };
  show(0);
  ui.progress.hidden = false;
  try {
    const c = await generate(mesh.positions, mesh.faces, { ...options, onProgress: show, signal: abort.signal });
    return { positions: Float64Array.from(c.positions), faces: Uint32Array.from(c.faces ?? c.indices ?? []) };
  } finally {
    ui.progressCancel.removeEventListener('click', cancel);
    ui.progress.hidden = true;
  }
}
