// The editor's models: the sample models listed in /models/index.json, and imported ones,
// each a mesh with its validated cage (and, for the samples, named cage poses).
import { Cage, CageError, parseObj, objPositions, SomiglianaError } from '../../src/index.ts';
import { checkCage, faceRecords, pointsOutside } from './cagecheck.ts';
import type { CageOrigin } from './cagecheck.ts';
import { ImportError, objToArrays } from './io.ts';
import type { MeshArrays } from './io.ts';
import type { StoredModel } from './state.ts';

/** Where a model's cage came from: a file, the automatic cage (its face count and offset), the box, or an edit. */
export type CageSource = { kind: 'file' } | { kind: 'auto'; faces: number; offset: number } | { kind: 'box' } | { kind: 'edited' };

/** The file's up axis: a z-up file is turned on import (x, y, z) → (x, z, −y) so that its z points up, and back on export. */
export type UpAxis = 'y' | 'z';

/** A sample model as /models/index.json lists it (file names relative to /models/). */
export interface ModelInfo {
  name: string;
  mesh: string;
  cage: string;
  poses: Record<string, string>;
}

export interface Model {
  /** `bar`, … or `custom:<file>`. */
  id: string;
  title: string;
  mesh: MeshArrays;
  /** The validated rest cage (owns wasm memory; disposed when the model is replaced). */
  cage: Cage;
  rest: Float64Array;
  poses: Record<string, Float64Array>;
  up: UpAxis;
  /** How error messages name the cage and number its faces. */
  origin: CageOrigin;
  source: CageSource;
}

/** A z-up file's positions in the editor's y-up frame (exact: a signed permutation). */
export function fromUp(p: Float64Array, up: UpAxis): Float64Array {
  if (up === 'y') return p;
  const out = new Float64Array(p.length);
  for (let i = 0; i < p.length; i += 3) out.set([p[i], p[i + 2], -p[i + 1]], i);
  return out;
}

/** Editor positions back in the file's frame. */
export function toUp(p: ArrayLike<number>, up: UpAxis): Float64Array {
  const out = Float64Array.from(p);
  if (up === 'y') return out;
  for (let i = 0; i < out.length; i += 3) out.set([p[i], -p[i + 2], p[i + 1]], i);
  return out;
}

async function fetchText(url: string): Promise<string> {
  const res = await fetch(url);
  if (!res.ok) throw new ImportError('fetch-failed', `could not load ${url} (HTTP ${res.status})`);
  return res.text();
}

/** The list of sample models. */
export async function loadModelIndex(): Promise<ModelInfo[]> {
  const res = await fetch('/models/index.json');
  if (!res.ok) throw new ImportError('fetch-failed', `could not load /models/index.json (HTTP ${res.status})`);
  return (await res.json()) as ModelInfo[];
}

/** Loads a sample model with its cage and poses (a pose whose vertex count differs from the cage's is left out). */
export async function loadBuiltin(info: ModelInfo): Promise<Model> {
  const base = '/models/';
  const [meshText, cageText, ...poseTexts] = await Promise.all([
    fetchText(base + info.mesh),
    fetchText(base + info.cage),
    ...Object.values(info.poses).map((p) => fetchText(base + p)),
  ]);
  const mesh = objToArrays(parseObj(meshText, info.mesh), info.mesh);
  const cageObj = objToArrays(parseObj(cageText, info.cage), info.cage);
  const origin = { name: info.cage, faceRecord: faceRecords(cageObj.obj!.faces) };
  const cage = validCage(cageObj, origin);
  const poses: Record<string, Float64Array> = {};
  Object.keys(info.poses).forEach((name, k) => {
    const p = objPositions(parseObj(poseTexts[k], info.poses[name]), 3);
    if (p.length === cage.positions.length) poses[name] = p;
  });
  return { id: info.name, title: info.name, mesh, cage, rest: Float64Array.from(cage.positions), poses, up: 'y', origin, source: { kind: 'file' } };
}

/** `Cage.mesh` of a cage, its error renumbered 1-based and naming the file (`origin`). */
export function validCage(c: MeshArrays, origin: CageOrigin): Cage {
  const r = checkCage(c.positions, c.faces, origin);
  if ('problem' in r) throw new CageError(r.problem.code, r.problem.message);
  return r.cage;
}

/** Validates a user's mesh and cage; throws a typed error naming the file and what is wrong (1-based numbers). */
export function customModel(title: string, mesh: MeshArrays, cageArrays: MeshArrays, options: { up?: UpAxis; origin?: CageOrigin; source?: CageSource } = {}): Model {
  const origin = options.origin ?? { name: cageArrays.obj ? 'the cage' : title, faceRecord: cageArrays.obj ? faceRecords(cageArrays.obj.faces) : undefined };
  const cage = validCage(cageArrays, origin);
  const outside = pointsOutside(cage, mesh, title);
  if (outside) {
    cage.dispose();
    throw new SomiglianaError(outside.code, outside.message);
  }
  const source = options.source ?? { kind: 'file' };
  return { id: `custom:${title}`, title, mesh, cage, rest: Float64Array.from(cage.positions), poses: {}, up: options.up ?? 'y', origin, source };
}

/** An imported model kept by the autosave (validated again: the cage may come from an older version). */
export function restoreModel(m: StoredModel): Model {
  const mesh: MeshArrays = { positions: m.meshPositions, faces: m.meshFaces };
  if (m.meshObj !== undefined) mesh.obj = parseObj(m.meshObj, m.title);
  const origin = { name: m.cageName ?? 'the cage', faceRecord: m.cageFaceRecord };
  const model = customModel(m.title, mesh, { positions: m.cagePositions, faces: m.cageFaces }, { up: m.up ?? 'y', origin, source: m.cageSource ?? { kind: 'file' } });
  model.id = m.id;
  return model;
}
