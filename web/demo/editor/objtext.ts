// OBJ text of a deformed editor mesh, in a module without three.js so that the animation
// export's worker (animexport.worker.ts) writes its frames with the same code as the page's
// mesh export (io.ts re-exports it).
import type { ObjData } from '../../src/index.ts';
import type { MeshArrays } from './io.ts';

/** OBJ text for a deformed mesh: the source file with moved vertices when there is one. */
export function writeMeshObj(m: MeshArrays, positions: ArrayLike<number>, writeObjFn: (d: ObjData, p: ArrayLike<number>) => string, title: string): string {
  if (m.obj) return writeObjFn(m.obj, positions);
  const lines = [`# ${title}, deformed with the Somigliana editor`];
  for (let i = 0; i < positions.length; i += 3) {
    lines.push(`v ${positions[i].toPrecision(9)} ${positions[i + 1].toPrecision(9)} ${positions[i + 2].toPrecision(9)}`);
  }
  for (let f = 0; f < m.faces.length; f += 3) lines.push(`f ${m.faces[f] + 1} ${m.faces[f + 1] + 1} ${m.faces[f + 2] + 1}`);
  return `${lines.join('\n')}\n`;
}
