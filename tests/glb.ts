// Reading an animated GLB as a player does: three's GLTFLoader parses it (in Node, from an
// ArrayBuffer) and the mesh at a time is the rest positions plus the morph targets weighted by
// the animation's weights at that time; and the Khronos validator's report.
import { Mesh } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import validator from 'gltf-validator';

/** The Khronos validator's errors (code and pointer), empty when the file is valid. */
export async function glbErrors(glb: Uint8Array): Promise<string[]> {
  const report = await validator.validateBytes(glb, { maxIssues: 100 });
  return report.issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`);
}

export interface PlayedGlb {
  /** The animation's key times. */
  times: Float32Array;
  /** The mesh at key `k`: rest + Σⱼ wⱼ(k) targetⱼ, xyz per vertex. */
  frame(k: number): Float64Array;
  /** The triangles (0-based), empty for points. */
  triangles: Uint32Array;
  morphTargets: number;
}

/** Parses `glb` with three's GLTFLoader and evaluates its morph-weight animation at each key. */
export async function playGlb(glb: Uint8Array): Promise<PlayedGlb> {
  const buffer = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
  const gltf = await new GLTFLoader().parseAsync(buffer, '');
  let mesh: Mesh | undefined;
  gltf.scene.traverse((o) => {
    if ((o as Mesh).isMesh || (o as { isPoints?: boolean }).isPoints) mesh = o as Mesh;
  });
  if (!mesh) throw new Error('no mesh in the GLB');
  const geo = mesh.geometry;
  const rest = geo.getAttribute('position');
  const targets = geo.morphAttributes.position ?? [];
  if (!geo.morphTargetsRelative) throw new Error('morph targets are not relative');
  const track = gltf.animations[0].tracks.find((t) => t.name.endsWith('.morphTargetInfluences'));
  if (!track) throw new Error('no morph weight track');
  const m = targets.length;
  return {
    times: Float32Array.from(track.times),
    morphTargets: m,
    triangles: geo.index ? Uint32Array.from(geo.index.array) : new Uint32Array(0),
    frame(k: number): Float64Array {
      const out = new Float64Array(rest.count * 3);
      for (let i = 0; i < rest.count; i++) {
        out[3 * i] = rest.getX(i);
        out[3 * i + 1] = rest.getY(i);
        out[3 * i + 2] = rest.getZ(i);
      }
      for (let j = 0; j < m; j++) {
        const w = track.values[k * m + j];
        if (w === 0) continue;
        const t = targets[j];
        for (let i = 0; i < rest.count; i++) {
          out[3 * i] += w * t.getX(i);
          out[3 * i + 1] += w * t.getY(i);
          out[3 * i + 2] += w * t.getZ(i);
        }
      }
      return out;
    },
  };
}
