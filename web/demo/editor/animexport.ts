// The timeline's exports and its built-in demonstration: every frame baked by the editor's
// worker pool (the page only interpolates the cages and assembles the file) into a GLB or a tar
// of OBJ files, with progress and cancel; and a 120° turn that shows what similarity-aware
// interpolation is for.
import { frameTimes, writeGlb, writeObj } from '../../src/index.ts';
import { download } from '../common/page.ts';
import { writeMeshObj } from './io.ts';
import { toUp } from './models.ts';
import { notice, ui } from './page.ts';
import { tar } from './tarfile.ts';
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

/**
 * Bakes every frame (k / fps over the keys' span) with the editor's deformer pool (its workers
 * deform; the page only interpolates the cages and assembles the file), with progress and cancel.
 */
export async function bakeAnimation(tl: Animation, kind: 'glb' | 'obj'): Promise<Uint8Array | null> {
  const m = tl.model;
  const lib = tl.library;
  const anim = tl.anim;
  if (!m || !lib || !anim) return null;
  if (lib.keys.length < 1) {
    notice('Key a pose first (Poses & animation → Timeline).', 4000);
    return null;
  }
  const pool = tl.ed.precompute.get(tl.ed.method);
  if (!pool) {
    notice('The deformer is still being computed; export when it is ready.', 4000);
    return null;
  }
  tl.pause();
  const [a, b] = lib.span;
  const times = frameTimes(a, b, lib.fps);
  const abort = new AbortController();
  tl.exporting = abort;
  const params = { ...tl.ed.params };
  ui.progress.hidden = false;
  const frames: Float64Array[] = [];
  try {
    for (let k = 0; k < times.length; k++) {
      if (abort.signal.aborted) {
        notice('Export cancelled.', 3000);
        return null;
      }
      ui.progressBar.value = k / times.length;
      ui.progressText.textContent = `exporting the animation: frame ${k + 1} / ${times.length}`;
      const pos = await pool.deform(anim.at(times[k]), params);
      frames.push(toUp(pos, m.up));
    }
    if (abort.signal.aborted) return null;
    const name = m.title.replace(/\.[a-z0-9]+$/i, '');
    let file: Uint8Array;
    if (kind === 'glb') {
      file = writeGlb({ positions: toUp(m.mesh.positions, m.up), triangles: m.mesh.faces, frames, times, name });
      download(`${name}-animation.glb`, new Blob([file as BlobPart], { type: 'model/gltf-binary' }));
    } else {
      file = tar(frames.map((p, k) => ({ name: `frame_${String(k).padStart(4, '0')}.obj`, text: writeMeshObj(m.mesh, p, (d, q) => writeObj(d, q), m.title) })));
      download(`${name}-frames.tar`, new Blob([file as BlobPart], { type: 'application/x-tar' }));
    }
    return file;
  } finally {
    if (tl.exporting === abort) tl.exporting = null;
    if (!tl.ed.precompute.busy) ui.progress.hidden = true;
  }
}
