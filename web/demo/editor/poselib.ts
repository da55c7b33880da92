// The pose library and the timeline's keys of the current model, as data: named cage poses
// (flat xyz in the editor's frame, the rest cage's vertex order), keys (a pose at a time), the
// frame rate, the interpolation and the loop; their compact form in the share link and the
// autosave, and the library file (JSON) that the README documents. No page code here.
import { CageAnimation, INTERPOLATIONS } from '../../src/index.ts';
import type { Interpolation } from '../../src/index.ts';
import { applyDelta, cageDelta } from './state.ts';

export interface Pose {
  name: string;
  cage: Float64Array;
}

export interface Key {
  time: number;
  pose: string;
}

/** The library in the share link and the autosave: poses as moves from the rest cage (as the state's cage). */
export interface AnimState {
  /** The rest cage's vertex count the poses are for. */
  vertices: number;
  poses: [string, [number, number, number, number][]][];
  keys: [number, string][];
  fps: number;
  interpolation: Interpolation;
  loop: boolean;
}

/** The library file's format name and version (README: "Pose library file"). */
export const LIBRARY_FORMAT = 'somigliana-pose-library';
const LIBRARY_VERSION = 1;

/** A pose library file that cannot be read: the message names the file and the entry. */
export class PoseLibraryError extends Error {
  readonly code: string;
  constructor(code: string, message: string) {
    super(message);
    this.name = 'PoseLibraryError';
    this.code = code;
  }
}

const finite = (x: unknown): x is number => typeof x === 'number' && Number.isFinite(x);

export class PoseLibrary {
  poses: Pose[] = [];
  /** Sorted by time, times distinct. */
  keys: Key[] = [];
  fps = 30;
  interpolation: Interpolation = 'similarity';
  loop = true;

  constructor(readonly rest: Float64Array) {}

  get(name: string): Pose | undefined {
    return this.poses.find((p) => p.name === name);
  }

  /** `base`, or `base 2`, `base 3`, … : a name no pose has. */
  freeName(base: string): string {
    const b = base.trim() || 'pose';
    if (!this.get(b)) return b;
    for (let i = 2; ; i++) if (!this.get(`${b} ${i}`)) return `${b} ${i}`;
  }

  private checkCage(cage: ArrayLike<number>, what: string): Float64Array {
    if (cage.length !== this.rest.length) {
      throw new PoseLibraryError('vertex-count-mismatch', `${what} has ${cage.length / 3} vertices; the rest cage has ${this.rest.length / 3}`);
    }
    for (let i = 0; i < cage.length; i++) {
      if (!finite(cage[i])) throw new PoseLibraryError('non-finite', `${what} has a non-finite coordinate at vertex ${Math.floor(i / 3) + 1}`);
    }
    return Float64Array.from(cage);
  }

  /** Adds a pose under a new name (`freeName` of `name`); returns the name used. */
  save(name: string, cage: ArrayLike<number>): string {
    const n = this.freeName(name);
    this.poses.push({ name: n, cage: this.checkCage(cage, `pose '${n}'`) });
    return n;
  }

  overwrite(name: string, cage: ArrayLike<number>): void {
    const p = this.need(name);
    p.cage = this.checkCage(cage, `pose '${name}'`);
  }

  rename(name: string, to: string): string {
    const p = this.need(name);
    const t = to.trim();
    if (!t) throw new PoseLibraryError('bad-name', 'a pose needs a name');
    if (t === name) return t;
    if (this.get(t)) throw new PoseLibraryError('name-taken', `a pose named '${t}' exists already`);
    p.name = t;
    for (const k of this.keys) if (k.pose === name) k.pose = t;
    return t;
  }

  /** Deletes the pose and its keys; returns how many keys went with it. */
  remove(name: string): number {
    this.need(name);
    this.poses = this.poses.filter((p) => p.name !== name);
    const before = this.keys.length;
    this.keys = this.keys.filter((k) => k.pose !== name);
    return before - this.keys.length;
  }

  private need(name: string): Pose {
    const p = this.get(name);
    if (!p) throw new PoseLibraryError('no-pose', `no pose named '${name}'`);
    return p;
  }

  /** Keys `pose` at `time` (replacing a key at that very time); returns the key's index. */
  addKey(time: number, pose: string): number {
    this.need(pose);
    if (!finite(time) || time < 0) throw new PoseLibraryError('bad-time', `a key's time must be a number ≥ 0, got ${time}`);
    this.keys = this.keys.filter((k) => k.time !== time);
    this.keys.push({ time, pose });
    this.keys.sort((a, b) => a.time - b.time);
    return this.keys.findIndex((k) => k.time === time);
  }

  /**
   * Moves key `i` to `time` (≥ 0), kept strictly between its neighbours' times when it would
   * meet one (a key does not jump over another: drag order is time order). Returns the time set.
   */
  moveKey(i: number, time: number): number {
    const k = this.keys[i];
    if (!k) return time;
    const gap = 1e-3;
    const lo = i > 0 ? this.keys[i - 1].time + gap : 0;
    const hi = i + 1 < this.keys.length ? this.keys[i + 1].time - gap : Infinity;
    k.time = Math.min(hi, Math.max(lo, Math.max(0, time)));
    return k.time;
  }

  removeKey(i: number): void {
    this.keys.splice(i, 1);
  }

  /** The first and last key times (0, 0 without keys). */
  get span(): [number, number] {
    return this.keys.length ? [this.keys[0].time, this.keys[this.keys.length - 1].time] : [0, 0];
  }

  /** The library's CageAnimation of the keys with `interpolation` (default: the library's); null without keys. */
  animation(interpolation: Interpolation = this.interpolation): CageAnimation | null {
    if (this.keys.length === 0) return null;
    return new CageAnimation(this.rest, this.keys.map((k) => ({ time: k.time, positions: this.need(k.pose).cage })), { dim: 3, interpolation });
  }

  state(): AnimState {
    return {
      vertices: this.rest.length / 3,
      poses: this.poses.map((p) => [p.name, cageDelta(this.rest, p.cage)]),
      keys: this.keys.map((k) => [k.time, k.pose]),
      fps: this.fps,
      interpolation: this.interpolation,
      loop: this.loop,
    };
  }

  /** Loads a state (already checked by `decodeAnim`) when it is for this cage's vertex count; returns whether it was. */
  load(s: AnimState): boolean {
    if (s.vertices !== this.rest.length / 3) return false;
    this.poses = [];
    for (const [name, delta] of s.poses) {
      if (!this.get(name) && delta.every(([i]) => i < this.rest.length / 3)) this.poses.push({ name, cage: applyDelta(this.rest, delta) });
    }
    this.keys = [];
    for (const [time, pose] of s.keys) if (this.get(pose) && !this.keys.some((k) => k.time === time)) this.keys.push({ time, pose });
    this.keys.sort((a, b) => a.time - b.time);
    this.fps = s.fps;
    this.interpolation = s.interpolation;
    this.loop = s.loop;
    return true;
  }

  /** The library file (README: "Pose library file"); `out` maps the editor's frame to the file's. */
  toJson(model: string, out: (p: Float64Array) => ArrayLike<number> = (p) => p): string {
    return JSON.stringify(
      {
        format: LIBRARY_FORMAT,
        version: LIBRARY_VERSION,
        model,
        vertexCount: this.rest.length / 3,
        poses: this.poses.map((p) => ({ name: p.name, vertices: Array.from(out(p.cage)) })),
        timeline: { fps: this.fps, interpolation: this.interpolation, loop: this.loop, keys: this.keys.map((k) => ({ time: k.time, pose: k.pose })) },
      },
      null,
      1,
    );
  }

  /**
   * Replaces the library by a file's (`file` names it in messages, `into` maps the file's frame
   * to the editor's). Nothing changes when the file is refused.
   */
  fromJson(text: string, file: string, into: (p: Float64Array) => Float64Array = (p) => p): void {
    let data: Record<string, unknown>;
    try {
      data = JSON.parse(text) as Record<string, unknown>;
    } catch (e) {
      throw new PoseLibraryError('bad-json', `${file}: not valid JSON (${(e as Error).message})`);
    }
    if (!data || data.format !== LIBRARY_FORMAT) throw new PoseLibraryError('bad-format', `${file}: not a pose library (expected "format": "${LIBRARY_FORMAT}")`);
    if (data.version !== LIBRARY_VERSION) throw new PoseLibraryError('bad-format', `${file}: version ${String(data.version)}; this editor reads version ${LIBRARY_VERSION}`);
    if (!Array.isArray(data.poses)) throw new PoseLibraryError('bad-format', `${file}: "poses" must be a list of {"name", "vertices"}`);
    const lib = new PoseLibrary(this.rest);
    data.poses.forEach((p: { name?: unknown; vertices?: unknown }, i: number) => {
      const where = `${file}: poses[${i}]`;
      if (typeof p?.name !== 'string' || !p.name.trim()) throw new PoseLibraryError('bad-format', `${where} needs a "name"`);
      if (lib.get(p.name)) throw new PoseLibraryError('bad-format', `${where}: the name '${p.name}' is used twice`);
      if (!Array.isArray(p.vertices) || !p.vertices.every(finite)) throw new PoseLibraryError('bad-format', `${where} ('${p.name}'): "vertices" must be finite numbers, 3 per cage vertex`);
      if (p.vertices.length !== this.rest.length) {
        throw new PoseLibraryError('vertex-count-mismatch', `${where} ('${p.name}') has ${p.vertices.length / 3} vertices; the rest cage has ${this.rest.length / 3}`);
      }
      lib.poses.push({ name: p.name, cage: into(Float64Array.from(p.vertices as number[])) });
    });
    const t = (data.timeline ?? {}) as { fps?: unknown; interpolation?: unknown; loop?: unknown; keys?: unknown };
    if (t.fps !== undefined) {
      if (!finite(t.fps) || t.fps <= 0 || t.fps > 240) throw new PoseLibraryError('bad-format', `${file}: timeline.fps must be a number in (0, 240]`);
      lib.fps = t.fps;
    }
    if (t.interpolation !== undefined) {
      if (!INTERPOLATIONS.includes(t.interpolation as Interpolation)) throw new PoseLibraryError('bad-format', `${file}: timeline.interpolation must be linear, smooth or similarity`);
      lib.interpolation = t.interpolation as Interpolation;
    }
    if (t.loop !== undefined) lib.loop = t.loop === true;
    const keys = t.keys ?? [];
    if (!Array.isArray(keys)) throw new PoseLibraryError('bad-format', `${file}: timeline.keys must be a list of {"time", "pose"}`);
    keys.forEach((k: { time?: unknown; pose?: unknown }, i: number) => {
      const where = `${file}: timeline.keys[${i}]`;
      if (!finite(k?.time) || k.time < 0) throw new PoseLibraryError('bad-format', `${where}.time must be a number of seconds ≥ 0`);
      if (typeof k.pose !== 'string' || !lib.get(k.pose)) throw new PoseLibraryError('bad-format', `${where}.pose must name a pose of the file, got ${JSON.stringify(k.pose)}`);
      if (lib.keys.some((x) => x.time === k.time)) throw new PoseLibraryError('bad-format', `${where}: two keys at ${k.time} s`);
      lib.keys.push({ time: k.time, pose: k.pose });
    });
    lib.keys.sort((a, b) => a.time - b.time);
    Object.assign(this, { poses: lib.poses, keys: lib.keys, fps: lib.fps, interpolation: lib.interpolation, loop: lib.loop });
  }
}

/** The library part of a decoded state, checked; anything unreadable gives null. */
export function decodeAnim(raw: unknown): AnimState | null {
  if (!raw || typeof raw !== 'object') return null;
  const o = raw as Partial<AnimState>;
  const delta = (d: unknown): boolean => Array.isArray(d) && d.every((e) => Array.isArray(e) && e.length === 4 && e.every(finite) && Number.isInteger(e[0]) && e[0] >= 0);
  const poses = Array.isArray(o.poses) ? o.poses.filter((p) => Array.isArray(p) && typeof p[0] === 'string' && delta(p[1])) : [];
  const keys = Array.isArray(o.keys) ? o.keys.filter((k) => Array.isArray(k) && finite(k[0]) && k[0] >= 0 && typeof k[1] === 'string') : [];
  if (!finite(o.vertices)) return null;
  return {
    vertices: o.vertices,
    poses,
    keys,
    fps: finite(o.fps) && o.fps > 0 && o.fps <= 240 ? o.fps : 30,
    interpolation: INTERPOLATIONS.includes(o.interpolation as Interpolation) ? (o.interpolation as Interpolation) : 'similarity',
    loop: o.loop !== false,
  };
}
