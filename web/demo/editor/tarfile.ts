// A tar archive of text files: the editor's OBJ-sequence export downloads one file, not one per
// frame (browsers handle many separate downloads poorly). Written entry by entry, so that the
// export's worker (animexport.worker.ts) encodes each frame as it arrives and keeps only bytes.

const enc = new TextEncoder();

/** One POSIX ustar entry: the 512-byte header, the file's bytes and the padding to 512. */
export function tarEntry(name: string, text: string): Uint8Array[] {
  const data = enc.encode(text);
  const h = new Uint8Array(512);
  const put = (s: string, at: number): void => h.set(enc.encode(s), at);
  put(name, 0);
  put('0000644\0', 100);
  put('0000000\0', 108);
  put('0000000\0', 116);
  put(`${data.length.toString(8).padStart(11, '0')}\0`, 124);
  put(`${Math.floor(Date.now() / 1000).toString(8).padStart(11, '0')}\0`, 136);
  put('        ', 148);
  put('0', 156);
  put('ustar\0' + '00', 257);
  let sum = 0;
  for (const b of h) sum += b;
  put(`${sum.toString(8).padStart(6, '0')}\0 `, 148);
  return [h, data, new Uint8Array((512 - (data.length % 512)) % 512)];
}

/** The end of an archive: two zero blocks. */
export function tarEnd(): Uint8Array {
  return new Uint8Array(1024);
}
