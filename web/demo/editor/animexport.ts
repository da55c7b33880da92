// The timeline's exports and its built-in demonstration: every frame sampled and the file (a GLB
// or a tar of OBJ files) written by the export's worker (animexport.worker.ts), each frame
// deformed by the editor's worker pool, with progress and cancel; and a 120° turn that shows what
// similarity-aware interpolation is for.
import { SomiglianaError } from '../../src/index.ts';
import { download } from '../common/page.ts';
import type { ExportReply, ExportRequest, ExportStart } from './animexport.worker.ts';
import { notice, ui } from './page.ts';
import type { Animation } from './timeline.ts';

/** A built-in demonstration: the rest pose and the rest cage turned 120° about the vertical axis, 2 s apart, side by side. */
export function turnDemo(tl: Animation): void {
  const m = tl.model;
  if (!m || !tl.library) return;
  const rest = m.rest;
  const c = [0, 1, 2].map((k) => {
    let s = 0;
    for (let i = k; i < rest.length; i += 3) s += rest[i];
    return s / (rest.length / 3);
  });
  const a = (2 * Math.PI) / 3;
  const turned = Float64Array.from(rest);
  for (let i = 0; i < rest.length; i += 3) {
    const x = rest[i] - c[0];
    const z = rest[i + 2] - c[2];
    turned[i] = c[0] + Math.cos(a) * x + Math.sin(a) * z;
    turned[i + 2] = c[2] - Math.sin(a) * x + Math.cos(a) * z;
  }
  const r = tl.library.save('rest', rest);
  const t = tl.library.save('turn 120°', turned);
  tl.library.keys = [];
  tl.library.addKey(0, r);
  tl.library.addKey(2, t);
  tl.library.interpolation = 'similarity';
  tl.changed();
  tl.setCompare(true);
  tl.seek(1);
  notice('At 1 s the cage is halfway through a 120° turn: linear interpolation shrinks it, similarity keeps its size.', 8000);
}

/** An error that crossed the worker boundary, typed again (its code kept). */
function revive(e: { name: string; code?: string; message: string }): Error {
  const err = e.code ? new SomiglianaError(e.code, e.message) : new Error(e.message);
  err.name = e.name;
  return err;
}

/**
 * Bakes every frame (k / fps over the keys' span) and downloads the file, with progress and
 * cancel. The export's worker (animexport.worker.ts) samples the cages and writes the file; each
 * frame's cage is deformed by the editor's deformer pool, already off the main thread, which
 * this page only relays to (a cage and a mesh's positions a frame, both transferred). Cancelling
 * terminates the export's worker. Resolves with the file, or null when cancelled or not started.
 */
export async function bakeAnimation(tl: Animation, kind: 'glb' | 'obj'): Promise<Blob | null> {
  const m = tl.model;
  const lib = tl.library;
  if (!m || !lib || !tl.anim) return null;
  if (lib.keys.length < 1) {
    notice('Key a pose first (Poses & animation → Timeline).', 4000);
    return null;
  }
  const pool = tl.ed.precompute.get(tl.ed.method);
  if (!pool) {
    notice('The deformer is still being computed; export when it is ready.', 4000);
    return null;
  }
  if (tl.exporting) {
    notice('An export is running: cancel it or wait for it to finish.', 3000);
    return null;
  }
  tl.pause();
  const name = m.title.replace(/\.[a-z0-9]+$/i, '');
  const job: ExportStart = {
    type: 'start',
    kind,
    rest: lib.rest,
    keys: lib.keys.map((k) => ({ time: k.time, positions: lib.get(k.pose)!.cage })),
    interpolation: lib.interpolation,
    fps: lib.fps,
    mesh: { positions: m.mesh.positions, faces: m.mesh.faces, obj: m.mesh.obj ? { positions: m.mesh.obj.positions, text: m.mesh.obj.text } : null },
    up: m.up,
    name,
    title: m.title,
  };
  const abort = new AbortController();
  tl.exporting = abort;
  const params = { ...tl.ed.params };
  ui.progress.hidden = false;
  ui.progressBar.value = 0;
  ui.progressText.textContent = 'exporting the animation: starting';
  const worker = new Worker(new URL('./animexport.worker.ts', import.meta.url), { type: 'module' });
  try {
    return await new Promise<Blob | null>((resolve, reject) => {
      abort.signal.addEventListener('abort', () => {
        worker.terminate();
        notice('Export cancelled.', 3000);
        resolve(null);
      });
      worker.addEventListener('error', (ev) => reject(new Error(`the export's worker failed: ${ev.message || 'it could not be started'}`)));
      worker.addEventListener('message', (ev: MessageEvent<ExportReply>) => {
        if (abort.signal.aborted) return;
        const r = ev.data;
        if (r.type === 'cage') {
          pool.deform(r.cage, params).then((positions) => {
            if (!abort.signal.aborted) worker.postMessage({ type: 'frame', k: r.k, positions } satisfies ExportRequest, [positions.buffer]);
          }, reject);
        } else if (r.type === 'progress') {
          ui.progressBar.value = r.phase === 'file' ? 1 : r.done / r.total;
          ui.progressText.textContent = r.phase === 'file' ? `exporting the animation: writing the ${kind === 'glb' ? 'GLB' : 'tar'} file` : `exporting the animation: frame ${r.done} / ${r.total}`;
        } else if (r.type === 'done') {
          download(`${name}-${kind === 'glb' ? 'animation.glb' : 'frames.tar'}`, r.file);
          resolve(r.file);
        } else reject(revive(r.error));
      });
      worker.postMessage(job satisfies ExportRequest);
    });
  } finally {
    worker.terminate();
    if (tl.exporting === abort) tl.exporting = null;
    if (!tl.ed.precompute.busy) ui.progress.hidden = true;
  }
}
