// Reading meshes and cages (OBJ through the library's parser; PLY, STL, glTF/GLB through three's
// loaders), a default box cage for a mesh imported alone, and writing OBJ / GLB / cage JSON.
import { BufferGeometry, Float32BufferAttribute, Mesh } from 'three';
import type { Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { PLYLoader } from 'three/examples/jsm/loaders/PLYLoader.js';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import { objTriangles, parseObj, SomiglianaError } from '../../src/index.ts';
import type { ObjData } from '../../src/index.ts';

/** A triangle mesh as flat arrays; `obj` keeps the OBJ source for a faithful export. */
export interface MeshArrays {
  positions: Float64Array;
  faces: Uint32Array;
  obj?: ObjData;
}

/** A file could not be read as a mesh. */
export class ImportError extends SomiglianaError {
  constructor(code: string, message: string) {
    super(code, message);
    this.name = 'ImportError';
  }
}

/** OBJ data as a triangle mesh (polygons fanned by the library's `objTriangles`). */
export function objToArrays(obj: ObjData, file: string): MeshArrays {
  const faces = objTriangles(obj);
  if (faces.length === 0) throw new ImportError('no-faces', `${file}: the OBJ file has vertices but no faces (\`f\` records)`);
  return { positions: obj.positions, faces, obj };
}

function geometryToArrays(input: BufferGeometry, file: string): MeshArrays {
  const pos = input.getAttribute('position');
  if (!pos || pos.count === 0) throw new ImportError('no-vertices', `${file}: no vertex positions found`);
  let g = input;
  if (!g.index) {
    if (pos.count % 3 !== 0 || pos.count === 0) throw new ImportError('no-faces', `${file}: no triangles found (a point cloud?)`);
    const bare = new BufferGeometry();
    bare.setAttribute('position', pos.clone());
    g = mergeVertices(bare, 1e-6);
    bare.dispose();
  }
  const p = g.getAttribute('position');
  const positions = new Float64Array(p.count * 3);
  for (let i = 0; i < p.count; i++) positions.set([p.getX(i), p.getY(i), p.getZ(i)], 3 * i);
  const faces = Uint32Array.from(g.index!.array);
  if (faces.length < 3) throw new ImportError('no-faces', `${file}: no triangles found`);
  return { positions, faces };
}

function collectScene(root: Object3D, file: string): MeshArrays {
  root.updateMatrixWorld(true);
  const positions: number[] = [];
  const faces: number[] = [];
  root.traverse((o) => {
    if (!(o instanceof Mesh)) return;
    const g = (o.geometry as BufferGeometry).clone();
    g.applyMatrix4(o.matrixWorld);
    const part = geometryToArrays(g, file);
    const base = positions.length / 3;
    for (const x of part.positions) positions.push(x);
    for (const f of part.faces) faces.push(f + base);
    g.dispose();
  });
  if (faces.length === 0) throw new ImportError('no-faces', `${file}: the glTF scene has no triangle meshes`);
  return { positions: Float64Array.from(positions), faces: Uint32Array.from(faces) };
}

function checkFinite(m: MeshArrays, file: string): MeshArrays {
  const n = m.positions.length / 3;
  for (let i = 0; i < m.positions.length; i++) {
    if (!Number.isFinite(m.positions[i])) throw new ImportError('non-finite', `${file}: vertex ${Math.floor(i / 3) + 1} has a non-finite coordinate`);
  }
  for (let f = 0; f < m.faces.length; f++) {
    if (m.faces[f] >= n) throw new ImportError('index-out-of-range', `${file}: face ${Math.floor(f / 3) + 1} refers to vertex ${m.faces[f] + 1} of ${n} (numbered from 1)`);
  }
  return m;
}

/** Reads a mesh file by its extension. Throws `ObjError` or `ImportError` with a readable message. */
export async function readMeshFile(file: File): Promise<MeshArrays> {
  const name = file.name;
  const ext = (/\.([a-z0-9]+)$/i.exec(name)?.[1] ?? '').toLowerCase();
  try {
    switch (ext) {
      case 'obj':
        return checkFinite(objToArrays(parseObj(await file.text(), name), name), name);
      case 'ply':
        return checkFinite(geometryToArrays(new PLYLoader().parse(await file.arrayBuffer()), name), name);
      case 'stl':
        return checkFinite(geometryToArrays(new STLLoader().parse(await file.arrayBuffer()), name), name);
      case 'gltf':
      case 'glb': {
        const gltf = await new GLTFLoader().parseAsync(await file.arrayBuffer(), '');
        return checkFinite(collectScene(gltf.scene, name), name);
      }
      default:
        throw new ImportError('unsupported-format', `${name}: unsupported file type '.${ext}'; use OBJ, PLY, STL, glTF or GLB (or a cage pose .json)`);
    }
  } catch (e) {
    if (e instanceof SomiglianaError || (e instanceof Error && (e as { code?: string }).code === 'bad-obj')) throw e;
    const msg = e instanceof Error ? e.message : String(e);
    throw new ImportError('unreadable-file', `${name}: could not be read as ${ext.toUpperCase()}: ${msg}`);
  }
}

/**
 * A closed box cage around `positions`, a margin of 6% of the diagonal away, its faces cut
 * into a grid (about cubic cells, at most 6 per side) so that it can bend. Faces point outward.
 */
export function boxCage(positions: Float64Array): MeshArrays {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], positions[i + k]);
      hi[k] = Math.max(hi[k], positions[i + k]);
    }
  }
  const diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  const m = 0.06 * diag;
  for (let k = 0; k < 3; k++) {
    lo[k] -= m;
    hi[k] += m;
  }
  const ext = [0, 1, 2].map((k) => hi[k] - lo[k]);
  const small = Math.min(...ext);
  const n = ext.map((e) => Math.max(1, Math.min(6, Math.round((2 * e) / small))));
  const index = new Map<string, number>();
  const pts: number[] = [];
  const vertex = (i: number, j: number, k: number): number => {
    const key = `${i},${j},${k}`;
    let v = index.get(key);
    if (v === undefined) {
      v = pts.length / 3;
      index.set(key, v);
      pts.push(lo[0] + (ext[0] * i) / n[0], lo[1] + (ext[1] * j) / n[1], lo[2] + (ext[2] * k) / n[2]);
    }
    return v;
  };
  const faces: number[] = [];
  // For each axis and side, the grid of that face; (u, v) are the other two axes.
  for (let axis = 0; axis < 3; axis++) {
    const u = (axis + 1) % 3;
    const w = (axis + 2) % 3;
    for (const side of [0, 1]) {
      for (let a = 0; a < n[u]; a++) {
        for (let b = 0; b < n[w]; b++) {
          const at = (da: number, db: number): number => {
            const c = [0, 0, 0];
            c[axis] = side * n[axis];
            c[u] = a + da;
            c[w] = b + db;
            return vertex(c[0], c[1], c[2]);
          };
          const q = [at(0, 0), at(1, 0), at(1, 1), at(0, 1)];
          // (u, w, axis) is right-handed, so u × w points along +axis: counter-clockwise on the +side.
          if (side === 1) faces.push(q[0], q[1], q[2], q[0], q[2], q[3]);
          else faces.push(q[0], q[2], q[1], q[0], q[3], q[2]);
        }
      }
    }
  }
  return { positions: Float64Array.from(pts), faces: Uint32Array.from(faces) };
}

/** An indexed geometry for a mesh (float32 positions, vertex order kept). */
export function meshGeometry(m: MeshArrays): BufferGeometry {
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(Float32Array.from(m.positions), 3));
  g.setIndex(Array.from(m.faces));
  g.computeVertexNormals();
  return g;
}

// Worker-safe (no three.js): the animation export's worker writes its OBJ frames with it too.
export { writeMeshObj } from './objtext.ts';

/** Binary glTF of an object. */
export async function writeGlb(object: Object3D): Promise<ArrayBuffer> {
  const result = await new GLTFExporter().parseAsync(object, { binary: true });
  if (!(result instanceof ArrayBuffer)) throw new Error('GLTFExporter returned JSON where a GLB was asked for');
  return result;
}
