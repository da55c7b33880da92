// The automatic cage: the library's `generateCage` wraps a mesh in a closed cage of about the
// asked face count, `offset` (a fraction of the mesh's bounding-box diagonal) away from it. Its
// progress shows in the progress panel, whose cancel button aborts it.
import { generateCage, SomiglianaError } from '../../src/index.ts';
import type { MeshArrays } from './io.ts';
import { ui } from './page.ts';

export interface AutoCageOptions {
  faces: number;
  offset: number;
}

/** Face-count and offset ranges of the sliders. */
export const AUTO_DEFAULTS: AutoCageOptions = { faces: 200, offset: 0.02 };
export const FACE_RANGE = { min: 50, max: 2000, step: 10 };
export const OFFSET_RANGE = { min: 0, max: 0.1, step: 0.005 };

/** An automatic cage for `mesh`, with progress; rejects with a `CageGenerationError` of code `cancelled` when cancelled. */
export async function autoCage(mesh: MeshArrays, name: string, options: AutoCageOptions): Promise<MeshArrays> {
  const abort = new AbortController();
  const cancel = (): void => abort.abort();
  ui.progressCancel.addEventListener('click', cancel);
  const show = (done: number, stage = 'starting'): void => {
    ui.progressBar.value = done;
    ui.progressText.textContent = `automatic cage for ${name} (${options.faces} faces, offset ${options.offset}): ${stage}, ${Math.round(100 * done)} %`;
  };
  show(0);
  ui.progress.hidden = false;
  try {
    return await generateCage(mesh.positions, mesh.faces, { ...options, onProgress: show, signal: abort.signal });
  } catch (e) {
    if (e instanceof SomiglianaError && e.code !== 'cancelled') throw new SomiglianaError(e.code, `${name}: ${e.message}`);
    throw e;
  } finally {
    ui.progressCancel.removeEventListener('click', cancel);
    ui.progress.hidden = true;
  }
}
