// The editor's models: the sample models listed in /models/index.json, and imported ones,
// each a mesh with its validated cage (and, for the samples, named cage poses).
import { Cage, parseObj, objPositions, SomiglianaError } from '../../src/index.ts';
import { ImportError, objToArrays } from './io.ts';
import type { MeshArrays } from './io.ts';
import type { StoredModel } from './state.ts';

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
  const cage = Cage.mesh(cageObj.positions, cageObj.faces);
  const poses: Record<string, Float64Array> = {};
  Object.keys(info.poses).forEach((name, k) => {
    const p = objPositions(parseObj(poseTexts[k], info.poses[name]), 3);
    if (p.length === cage.positions.length) poses[name] = p;
  });
  return { id: info.name, title: info.name, mesh, cage, rest: Float64Array.from(cage.positions), poses };
}

/** Validates a user's mesh and cage; throws a typed error naming what is wrong. */
export function customModel(title: string, mesh: MeshArrays, cageArrays: MeshArrays): Model {
  const cage = Cage.mesh(cageArrays.positions, cageArrays.faces);
  try {
    const inside = cage.inside(mesh.positions);
    let outside = 0;
    let first = -1;
    for (let i = 0; i < inside.length; i++) {
      if (!inside[i]) {
        outside++;
        if (first < 0) first = i;
      }
    }
    if (outside > 0) {
      const p = Array.from(mesh.positions.subarray(3 * first, 3 * first + 3), (x) => x.toPrecision(4)).join(', ');
      throw new SomiglianaError(
        'points-outside',
        `${title}: ${outside} of ${inside.length} mesh vertices lie outside the cage (the first is vertex ${first}, at ${p}); the cage must enclose the whole mesh`,
      );
    }
  } catch (e) {
    cage.dispose();
    throw e;
  }
  return { id: `custom:${title}`, title, mesh, cage, rest: Float64Array.from(cage.positions), poses: {} };
}

/** An imported model kept by the autosave (validated again: the cage may come from an older version). */
export function restoreModel(m: StoredModel): Model {
  const mesh: MeshArrays = { positions: m.meshPositions, faces: m.meshFaces };
  if (m.meshObj !== undefined) mesh.obj = parseObj(m.meshObj, m.title);
  const model = customModel(m.title, mesh, { positions: m.cagePositions, faces: m.cageFaces });
  model.id = m.id;
  return model;
}
