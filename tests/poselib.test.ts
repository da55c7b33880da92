// The editor's pose library as data (web/demo/editor/poselib.ts): names, keys that follow renames
// and deletions, keys dragged without passing each other, the state of the share link, and the
// library file: written, read back, and refused with messages that name the file and the entry.
import { describe, expect, it } from 'vitest';
import { CageAnimation } from '../web/src/index.ts';
import { PoseLibrary, PoseLibraryError, decodeAnim } from '../web/demo/editor/poselib.ts';
import { CUBE, maxAbsDiff } from './helpers.ts';

const REST = Float64Array.from(CUBE);
const moved = (d: number) => REST.map((x, i) => (i === 3 ? x + d : x));

function library(): PoseLibrary {
  const lib = new PoseLibrary(REST);
  lib.save('rest', REST);
  lib.save('a', moved(0.5));
  lib.save('b', moved(1));
  lib.addKey(0, 'rest');
  lib.addKey(1, 'a');
  lib.addKey(2, 'b');
  return lib;
}

function refused(f: () => unknown, code: string, text: RegExp): void {
  let err: unknown;
  try {
    f();
  } catch (e) {
    err = e;
  }
  expect(err).toBeInstanceOf(PoseLibraryError);
  expect((err as PoseLibraryError).code).toBe(code);
  expect((err as Error).message).toMatch(text);
}

describe('PoseLibrary', () => {
  it('names poses uniquely; rename and delete carry the keys along', () => {
    const lib = library();
    expect(lib.save('a', REST)).toBe('a 2');
    expect(lib.rename('a', 'lifted')).toBe('lifted');
    expect(lib.keys.map((k) => k.pose)).toEqual(['rest', 'lifted', 'b']);
    refused(() => lib.rename('b', 'lifted'), 'name-taken', /'lifted' exists already/);
    expect(lib.remove('lifted')).toBe(1);
    expect(lib.keys.map((k) => k.pose)).toEqual(['rest', 'b']);
    refused(() => lib.save('x', REST.slice(3)), 'vertex-count-mismatch', /7 vertices; the rest cage has 8/);
  });

  it('a dragged key stops short of its neighbours; the animation is the library CageAnimation of the keys', () => {
    const lib = library();
    expect(lib.moveKey(1, 5)).toBeCloseTo(2 - 1e-3, 12);
    expect(lib.moveKey(1, -3)).toBeCloseTo(1e-3, 12);
    lib.moveKey(1, 0.5);
    const anim = lib.animation('smooth')!;
    const own = new CageAnimation(REST, lib.keys.map((k) => ({ time: k.time, positions: lib.get(k.pose)!.cage })), { interpolation: 'smooth' });
    for (const t of [0.2, 0.5, 1.3]) expect(maxAbsDiff(anim.at(t), own.at(t))).toBe(0);
  });

  it('the state (share link, autosave) and the file give the same library back', () => {
    const lib = library();
    lib.fps = 24;
    lib.interpolation = 'smooth';
    const again = new PoseLibrary(REST);
    expect(again.load(decodeAnim(JSON.parse(JSON.stringify(lib.state())))!)).toBe(true);
    expect(again.state()).toEqual(lib.state());
    expect(new PoseLibrary(REST.slice(3)).load(lib.state())).toBe(false);
    const file = new PoseLibrary(REST);
    file.fromJson(lib.toJson('cube'), 'lib.json');
    expect(file.state()).toEqual(lib.state());
    expect(maxAbsDiff(file.get('b')!.cage, moved(1))).toBe(0);
  });

  it('refuses a bad library file, naming the file and the entry, and keeps what it had', () => {
    const lib = library();
    const good = JSON.parse(lib.toJson('cube'));
    const bad = (patch: (d: typeof good) => void): string => {
      const d = structuredClone(good);
      patch(d);
      return JSON.stringify(d);
    };
    refused(() => lib.fromJson('{', 'l.json'), 'bad-json', /^l\.json: not valid JSON/);
    refused(() => lib.fromJson('{"poses": []}', 'l.json'), 'bad-format', /l\.json: not a pose library/);
    refused(() => lib.fromJson(bad((d) => (d.poses[1].vertices = d.poses[1].vertices.slice(3))), 'l.json'), 'vertex-count-mismatch', /l\.json: poses\[1\] \('a'\) has 7 vertices; the rest cage has 8/);
    refused(() => lib.fromJson(bad((d) => (d.poses[2].name = 'a')), 'l.json'), 'bad-format', /poses\[2\]: the name 'a' is used twice/);
    refused(() => lib.fromJson(bad((d) => (d.timeline.keys[1].pose = 'z')), 'l.json'), 'bad-format', /timeline\.keys\[1\]\.pose must name a pose of the file, got "z"/);
    refused(() => lib.fromJson(bad((d) => (d.timeline.interpolation = 'cubic')), 'l.json'), 'bad-format', /timeline\.interpolation must be linear, smooth or similarity/);
    expect(lib.poses.map((p) => p.name)).toEqual(['rest', 'a', 'b']);
    expect(lib.keys).toHaveLength(3);
  });
});
