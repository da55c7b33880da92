// The pose library's files: one pose as an OBJ deformed cage (the rest cage's vertex order and
// faces, in the file's up axis) and the whole library as one JSON file (format: README, "Editor:
// meshes, cages and poses"), written and read for the Animation of timeline.ts.
import { objPositions, parseObj } from '../../src/index.ts';
import { download } from '../common/page.ts';
import { fromUp, toUp } from './models.ts';
import { notice } from './page.ts';
import { PoseLibraryError } from './poselib.ts';
import type { Animation } from './timeline.ts';

export function poseObj(tl: Animation, name: string): string {
  tl.need(name);
  const m = tl.model!;
  const p = toUp(tl.library!.get(name)!.cage, m.up);
  const lines = [`# pose '${name}' of ${m.title}: a deformed cage written by the Somigliana editor`];
  for (let i = 0; i < p.length; i += 3) lines.push(`v ${p[i]} ${p[i + 1]} ${p[i + 2]}`);
  const f = m.cage.faces;
  for (let i = 0; i < f.length; i += 3) lines.push(`f ${f[i] + 1} ${f[i + 1] + 1} ${f[i + 2] + 1}`);
  return `${lines.join('\n')}\n`;
}

export function exportPose(tl: Animation, name: string): void {
  download(`${name.replace(/[^\w.-]+/g, '_')}.obj`, poseObj(tl, name), 'model/obj');
}

export async function importPose(tl: Animation, file: File): Promise<void> {
  const m = tl.model;
  if (!m || !tl.library) return;
  const p = objPositions(parseObj(await file.text(), file.name), 3);
  if (p.length !== m.rest.length) {
    throw new PoseLibraryError('vertex-count-mismatch', `${file.name}: the pose has ${p.length / 3} vertices, the rest cage (${m.origin.name}) has ${m.rest.length / 3}`);
  }
  tl.savePose(file.name.replace(/\.obj$/i, ''), fromUp(p, m.up));
}

export function libraryJson(tl: Animation): string {
  const m = tl.model!;
  return tl.library!.toJson(m.id, (p) => toUp(p, m.up));
}

export function exportLibrary(tl: Animation): void {
  if (!tl.model) return;
  download(`${tl.model.title.replace(/\.[a-z0-9]+$/i, '')}-poses.json`, libraryJson(tl), 'application/json');
}

export async function importLibrary(tl: Animation, file: File): Promise<void> {
  const m = tl.model;
  if (!m || !tl.library) return;
  tl.pause();
  tl.library.fromJson(await file.text(), file.name, (p) => fromUp(p, m.up));
  tl.time = tl.library.span[0];
  tl.changed();
  notice(`${file.name}: ${tl.library.poses.length} poses and ${tl.library.keys.length} keys loaded.`, 3000);
}
