// Entry of the bounded import calls of tests/prop-import.test.ts: the editor's import path
// (web/demo/editor/io.ts) for a file given as name and bytes, run in a worker thread.
import { readMeshFile } from '../web/demo/editor/io.ts';

/** `readMeshFile` on a File made of `bytes`, as plain arrays. */
export async function readBytes(name: string, bytes: Uint8Array<ArrayBuffer>): Promise<{ positions: number[]; faces: number[] }> {
  const m = await readMeshFile(new File([bytes], name));
  return { positions: Array.from(m.positions), faces: Array.from(m.faces) };
}
