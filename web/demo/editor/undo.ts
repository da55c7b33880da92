// What one undo step holds (the cage pose, the deformer parameters, the deformer and the side-by-side
// one), how a step is put back, and the undo history kept in localStorage so that it survives a
// reload (the poses as moves from the rest cage, as in the state link).
import type { Method } from '../../src/index.ts';
import type { Editor } from './editor.ts';
import { History } from './history.ts';
import { notice } from './page.ts';
import { applyDelta, cageDelta } from './state.ts';
import type { EditorParams, EditorState } from './state.ts';

export interface Snapshot {
  cage: Float64Array;
  params: EditorParams;
  method: Method;
  compare: Method | null;
}

export function copySnapshot(s: Snapshot): Snapshot {
  return { cage: s.cage.slice(), params: { ...s.params }, method: s.method, compare: s.compare };
}

export function snapshot(ed: Editor): Snapshot {
  return { cage: Float64Array.from(ed.cagePos), params: { ...ed.params }, method: ed.method, compare: ed.compare };
}

/** True when the settings (parameters, deformers) of `a` and `b` differ. */
export function settingsDiffer(a: Snapshot, b: Snapshot): boolean {
  const p = a.params;
  const q = b.params;
  return a.method !== b.method || a.compare !== b.compare || p.nu !== q.nu || p.blend !== q.blend || p.bulging !== q.bulging || p.sigma !== q.sigma || (p.rotations ?? 'vertex') !== (q.rotations ?? 'vertex');
}

/** Puts a step back: parameters (and the panel), the deformers (their pools are usually kept), the pose. */
export async function applySnapshot(ed: Editor, s: Snapshot): Promise<void> {
  Object.assign(ed.params, s.params);
  for (const c of ed.panel?.gui.controllersRecursive() ?? []) c.updateDisplay();
  ed.panel?.showSettings();
  ed.setPose(s.cage);
  if (s.method !== ed.method) await ed.setMethod(s.method);
  if (s.compare !== ed.compare) await ed.setCompare(s.compare);
  ed.requestDeform();
}

/**
 * The editor's undo history: a step is pushed when a pose edit ends (`poseDone`) or a setting is
 * let go of (`settingsDone`, measured against the state at the last step).
 */
export class Undo {
  readonly steps = new History<Snapshot>(copySnapshot);
  private last: Snapshot | null = null;

  constructor(private readonly ed: Editor) {}

  /** A new model: no steps. */
  reset(): void {
    this.steps.clear();
    this.last = snapshot(this.ed);
  }

  /** A pose edit from `before` ended: one step, unless nothing moved (false). */
  poseDone(before: Float64Array): boolean {
    const ed = this.ed;
    if (before.every((x, i) => x === ed.cagePos[i])) return false;
    this.steps.push({ ...(this.last ?? snapshot(ed)), cage: before });
    this.last = snapshot(ed);
    return true;
  }

  /** A setting (ν, blend, σ, bulging, a deformer) was changed and let go of: one step. */
  settingsDone(): void {
    const now = snapshot(this.ed);
    if (!this.last || !settingsDiffer(this.last, now)) return;
    this.steps.push({ ...this.last, cage: now.cage });
    this.last = now;
    this.ed.scheduleSave();
  }

  undo(): void {
    const prev = this.steps.undo(snapshot(this.ed));
    if (!prev) return notice('Nothing to undo.', 1500);
    this.restore(prev);
  }

  redo(): void {
    const next = this.steps.redo(snapshot(this.ed));
    if (!next) return notice('Nothing to redo.', 1500);
    this.restore(next);
  }

  private restore(s: Snapshot): void {
    this.last = copySnapshot(s);
    this.ed.track(applySnapshot(this.ed, s));
  }
}

const KEY = 'somigliana.editor.history';
/** Steps kept across a reload (each way). */
const KEPT = 50;

interface StoredStep {
  cage: EditorState['cage'];
  params: EditorParams;
  method: Method;
  compare: Method | null;
}

export interface StoredHistory {
  model: string;
  vertices: number;
  undo: StoredStep[];
  redo: StoredStep[];
}

/** Writes the undo history of the current model (not while the rest cage is edited). */
export function saveHistory(ed: Editor): void {
  const m = ed.model;
  if (!m || ed.edit.active) return;
  const store = (s: Snapshot): StoredStep => ({ cage: cageDelta(m.rest, s.cage), params: s.params, method: s.method, compare: s.compare });
  const { undo, redo } = ed.history.steps.stacks();
  const h: StoredHistory = { model: m.id, vertices: m.rest.length / 3, undo: undo.slice(-KEPT).map(store), redo: redo.slice(-KEPT).map(store) };
  try {
    localStorage.setItem(KEY, JSON.stringify(h));
  } catch {
    // storage full or disabled: the history is simply not kept
  }
}

/** The saved history as stored (read before the model opens: its autosave writes the key again). */
export function readHistory(): StoredHistory | null {
  try {
    return JSON.parse(localStorage.getItem(KEY) ?? 'null') as StoredHistory | null;
  } catch {
    return null;
  }
}

/** Restores a saved history if it is this model's (same id and vertex count); anything unreadable is ignored. */
export function loadHistory(ed: Editor, h: StoredHistory | null): void {
  const m = ed.model;
  if (!m || !h || h.model !== m.id || h.vertices !== m.rest.length / 3 || !Array.isArray(h.undo) || !Array.isArray(h.redo)) return;
  const ok = (s: StoredStep): boolean => Array.isArray(s?.cage) && typeof s.params === 'object' && typeof s.method === 'string';
  const load = (s: StoredStep): Snapshot => ({ cage: applyDelta(m.rest, s.cage), params: { ...ed.params, ...s.params }, method: s.method, compare: s.compare ?? null });
  if (!h.undo.every(ok) || !h.redo.every(ok)) return;
  ed.history.steps.load(h.undo.map(load), h.redo.map(load));
}
