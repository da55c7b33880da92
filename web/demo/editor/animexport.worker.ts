// The animation export's worker: it samples the cage at every frame (the library's
// CageAnimation), asks the page for each frame's deformation (the page hands the cage to the
// editor's deformer pool, whose workers deform it) and assembles the file, a GLB (writeGlb) or a
// tar of OBJ files, so that none of this runs on the page's main thread. Started by
// animexport.ts as `new Worker(new URL('./animexport.worker.ts', import.meta.url), { type: 'module' })`;
// cancelling terminates it.
//
// Protocol (plain objects; typed arrays transferred where marked):
// - page → worker `ExportStart`: the keys, the interpolation, the frame rate and the mesh.
// - worker → page `{ type: 'cage', k, cage }` (transferred): deform frame k's cage;
//   page → worker `{ type: 'frame', k, positions }` (transferred): its deformed mesh, the
//   editor's frame. One frame is asked at a time, in order.
// - worker → page `{ type: 'progress', done, total, phase }` after every frame and before the
//   file is written; `{ type: 'done', file, bytes }` with the finished file as a Blob (posting a
//   Blob passes a reference, not a copy); `{ type: 'error', error: { name, code, message } }`.
import { CageAnimation, frameTimes, writeGlb, writeObj } from '../../src/index.ts';
import type { Interpolation, ObjData } from '../../src/index.ts';
import { writeMeshObj } from './objtext.ts';
import { tarEnd, tarEntry } from './tarfile.ts';

export interface ExportStart {
  type: 'start';
  kind: 'glb' | 'obj';
  /** The rest cage and the keys' cages (the editor's frame). */
  rest: Float64Array;
  keys: { time: number; positions: Float64Array }[];
  interpolation: Interpolation;
  fps: number;
  /** The rest mesh (the editor's frame), its triangles and, for an OBJ source, its text lines. */
  mesh: { positions: Float64Array; faces: Uint32Array; obj: { positions: Float64Array; text: string[] } | null };
  /** The file's up axis: a z-up file's frames are turned back (as models.ts `toUp`). */
  up: 'y' | 'z';
  name: string;
  title: string;
}

export type ExportRequest = ExportStart | { type: 'frame'; k: number; positions: Float32Array };

export type ExportReply =
  | { type: 'cage'; k: number; cage: Float64Array }
  | { type: 'progress'; done: number; total: number; phase: 'frames' | 'file' }
  | { type: 'done'; file: Blob; bytes: number }
  | { type: 'error'; error: { name: string; code?: string; message: string } };

interface Scope {
  postMessage(message: ExportReply, transfer?: Transferable[]): void;
  addEventListener(type: 'message', listener: (ev: MessageEvent<ExportRequest>) => void): void;
}
const scope = globalThis as unknown as Scope;

let job: ExportStart | null = null;
let anim: CageAnimation | null = null;
let times: Float64Array = new Float64Array(0);
/** GLB: every frame's positions (the file's frame); OBJ: the tar's bytes so far. */
const frames: Float32Array[] = [];
const parts: Uint8Array[] = [];

/** Editor positions back in the file's frame, in place: (x, y, z) → (x, −z, y) for a z-up file (models.ts `toUp`). */
function toUpInPlace(p: Float32Array, up: 'y' | 'z'): Float32Array {
  if (up === 'y') return p;
  for (let i = 0; i < p.length; i += 3) {
    const y = p[i + 1];
    p[i + 1] = -p[i + 2];
    p[i + 2] = y;
  }
  return p;
}

function toUp(p: Float64Array, up: 'y' | 'z'): Float64Array {
  const out = Float64Array.from(p);
  if (up === 'z') for (let i = 0; i < p.length; i += 3) out.set([p[i], -p[i + 2], p[i + 1]], i);
  return out;
}

function askCage(k: number): void {
  const cage = anim!.at(times[k]);
  scope.postMessage({ type: 'cage', k, cage }, [cage.buffer]);
}

function start(j: ExportStart): void {
  job = j;
  anim = new CageAnimation(j.rest, j.keys, { dim: 3, interpolation: j.interpolation });
  times = frameTimes(anim.start, anim.end, j.fps);
  askCage(0);
}

function frame(k: number, positions: Float32Array): void {
  const j = job!;
  // The next frame is deformed by the pool while this one is stored.
  if (k + 1 < times.length) askCage(k + 1);
  const p = toUpInPlace(positions, j.up);
  if (j.kind === 'glb') frames.push(p);
  else {
    const mesh = { positions: j.mesh.positions, faces: j.mesh.faces, obj: j.mesh.obj ? ({ ...j.mesh.obj, faces: [], lines: [], dim: 3 } as ObjData) : undefined };
    parts.push(...tarEntry(`frame_${String(k).padStart(4, '0')}.obj`, writeMeshObj(mesh, p, (d, q) => writeObj(d, q), j.title)));
  }
  scope.postMessage({ type: 'progress', done: k + 1, total: times.length, phase: 'frames' });
  if (k + 1 < times.length) return;
  scope.postMessage({ type: 'progress', done: times.length, total: times.length, phase: 'file' });
  let file: Blob;
  if (j.kind === 'glb') {
    const glb = writeGlb({ positions: toUp(j.mesh.positions, j.up), triangles: j.mesh.faces, frames, times, name: j.name });
    file = new Blob([glb as BlobPart], { type: 'model/gltf-binary' });
  } else {
    file = new Blob([...parts, tarEnd()] as BlobPart[], { type: 'application/x-tar' });
  }
  scope.postMessage({ type: 'done', file, bytes: file.size });
  frames.length = 0;
  parts.length = 0;
}

scope.addEventListener('message', (ev) => {
  const m = ev.data;
  try {
    if (m.type === 'start') start(m);
    else if (m.type === 'frame') frame(m.k, m.positions);
  } catch (e) {
    const err = e instanceof Error ? e : new Error(String(e));
    const code = (err as { code?: unknown }).code;
    scope.postMessage({ type: 'error', error: { name: err.name, code: typeof code === 'string' ? code : undefined, message: err.message } });
  }
});
