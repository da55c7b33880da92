// The teaching tool's state as the user edits it (rest and deformed cage, parameters, content,
// preset, picture): the undo and redo history of every edit, its autosave in localStorage, and
// its encoding in the URL (`#state=…`, base64url JSON) for a share link, like the editor's. A
// user's picture is named by its id (picture.ts keeps the pixels): in the autosave, not in a link.

import type { Bulging, DeformParams } from '../../src/index.ts';
import type { Content } from './scene.ts';
import { base64url, loadText, saveText, stateFromUrl, unbase64url, urlWithState } from '../common/urlstate.ts';

export interface TeachState {
  rest: number[];
  deformed: number[];
  params: Required<DeformParams>;
  content: Content;
  preset: string;
  /** The picture's id (picture.ts): 'default', or a user's picture; never in a link. */
  picture: string;
}

const VERSION = 1;
const STORAGE_KEY = 'somigliana-teach-state';
const INTRO_KEY = 'somigliana-teach-intro-seen';
const BULGING: Bulging[] = ['none', 'solid-angle', 'swept-volume'];
const CONTENTS: Content[] = ['picture', 'grid', 'glyph'];

/** A typed error of the page's own (shown in the error panel, not logged). */
export class TeachError extends Error {
  readonly code: string;
  constructor(code: string, message: string) {
    super(message);
    this.name = 'TeachError';
    this.code = code;
  }
}

/** Positions kept to 6 decimals: the link stays short and the cage the same to the eye. */
const round = (v: ArrayLike<number>): number[] => Array.from(v, (x) => Math.round(x * 1e6) / 1e6);

/** The state as text; with `withPicture`, the picture's id too (the autosave; a link has none). */
export function encodeState(s: TeachState, withPicture = false): string {
  const { picture, ...shared } = s;
  return base64url(JSON.stringify({ v: VERSION, ...shared, rest: round(s.rest), deformed: round(s.deformed), ...(withPicture ? { picture } : {}) }));
}

/** Decodes and checks a state; throws a readable TeachError on anything else. */
export function decodeState(text: string): TeachState {
  let o: Partial<TeachState> & { v?: unknown };
  try {
    o = JSON.parse(unbase64url(text)) ?? {};
  } catch {
    throw new TeachError('bad-state', 'teach: the state in the link is not readable (a truncated or edited link?); the default cage is shown');
  }
  if (o.v !== VERSION) throw new TeachError('bad-state', `teach: the link’s state has version ${String(o.v)}; this page reads version ${VERSION}`);
  const flat = (a: unknown): a is number[] => Array.isArray(a) && a.length >= 6 && a.length % 2 === 0 && a.every((x) => typeof x === 'number' && Number.isFinite(x));
  if (!flat(o.rest) || !flat(o.deformed) || o.rest.length !== o.deformed.length) {
    throw new TeachError('bad-state', 'teach: the link’s cage is not a list of at least 3 vertices (x, y) with as many deformed ones');
  }
  const p = (o.params ?? {}) as Partial<Required<DeformParams>>;
  const num = (x: unknown, d: number, lo: number, hi: number): number => (typeof x === 'number' && Number.isFinite(x) ? Math.min(hi, Math.max(lo, x)) : d);
  return {
    rest: o.rest,
    deformed: o.deformed,
    params: {
      nu: num(p.nu, 0.3, 0, 0.49),
      blend: num(p.blend, 0, 0, 1),
      bulging: BULGING.includes(p.bulging as Bulging) ? (p.bulging as Bulging) : 'swept-volume',
      sigma: num(p.sigma, 0, 0, 3),
      rotations: p.rotations === 'point' ? 'point' : 'vertex',
    },
    content: CONTENTS.includes(o.content as Content) ? (o.content as Content) : 'picture',
    preset: typeof o.preset === 'string' ? o.preset : '',
    picture: typeof o.picture === 'string' && /^user[\w-]{1,40}$/.test(o.picture) ? o.picture : 'default',
  };
}

export function urlFor(s: TeachState): string {
  return urlWithState(encodeState(s));
}

export function saveLocal(s: TeachState): void {
  saveText(STORAGE_KEY, encodeState(s, true));
}

/**
 * The state to open: the link's, else the last visit's (null: neither). A link showing the last
 * visit's very state (a reload: the address carries the state) gets that visit's picture back.
 */
export function openingState(): TeachState | null {
  const link = stateFromUrl();
  const local = loadText(STORAGE_KEY);
  if (!link) return local ? decodeState(local) : null;
  const s = decodeState(link);
  try {
    const last = local ? decodeState(local) : null;
    if (last && same({ ...last, picture: s.picture }, s)) s.picture = last.picture;
  } catch {
    // an unreadable autosave: the link alone
  }
  return s;
}

export function introSeen(): boolean {
  try {
    return localStorage.getItem(INTRO_KEY) === '1';
  } catch {
    return false;
  }
}

export function markIntroSeen(): void {
  try {
    localStorage.setItem(INTRO_KEY, '1');
  } catch {
    // the intro shows again next time
  }
}

const same = (a: TeachState, b: TeachState): boolean => JSON.stringify(a) === JSON.stringify(b);

/** Undo and redo over whole states: `commit` after each edit records what it replaced. */
export class History {
  private past: TeachState[] = [];
  private future: TeachState[] = [];
  constructor(private current: TeachState) {}

  get canUndo(): boolean {
    return this.past.length > 0;
  }
  get canRedo(): boolean {
    return this.future.length > 0;
  }
  get depth(): number {
    return this.past.length;
  }
  /** Every state it holds (the past, the current one, the future). */
  get states(): TeachState[] {
    return [...this.past, this.current, ...this.future];
  }

  /** Records `now` as the state after an edit; false when nothing changed. */
  commit(now: TeachState): boolean {
    if (same(now, this.current)) return false;
    this.past.push(this.current);
    if (this.past.length > 200) this.past.shift();
    this.future = [];
    this.current = now;
    return true;
  }

  undo(): TeachState | null {
    const s = this.past.pop();
    if (!s) return null;
    this.future.push(this.current);
    this.current = s;
    return s;
  }

  redo(): TeachState | null {
    const s = this.future.pop();
    if (!s) return null;
    this.past.push(this.current);
    this.current = s;
    return s;
  }
}
