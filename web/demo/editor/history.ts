// Undo and redo: the editor pushes what it held before each finished edit (the cage pose; in
// cage edit mode, the rest cage with its faces).

/** Undo/redo of snapshots taken before each committed edit; `copy` makes a snapshot independent. */
export class History<T = Float64Array> {
  private undoStack: T[] = [];
  private redoStack: T[] = [];
  private limit = 200;

  constructor(private readonly copy: (t: T) => T = (t) => (t as Float64Array).slice() as T) {}

  /** Records `before` as the state to go back to; clears redo. */
  push(before: T): void {
    this.undoStack.push(this.copy(before));
    if (this.undoStack.length > this.limit) this.undoStack.shift();
    this.redoStack = [];
  }

  undo(current: T): T | null {
    const prev = this.undoStack.pop();
    if (!prev) return null;
    this.redoStack.push(this.copy(current));
    return prev;
  }

  redo(current: T): T | null {
    const next = this.redoStack.pop();
    if (!next) return null;
    this.undoStack.push(this.copy(current));
    return next;
  }

  /** Both stacks, oldest first (for saving). */
  stacks(): { undo: readonly T[]; redo: readonly T[] } {
    return { undo: this.undoStack, redo: this.redoStack };
  }

  /** Replaces both stacks (a saved history). */
  load(undo: T[], redo: T[]): void {
    this.undoStack = undo.slice(-this.limit);
    this.redoStack = redo.slice(-this.limit);
  }

  clear(): void {
    this.undoStack = [];
    this.redoStack = [];
  }

  get canUndo(): boolean {
    return this.undoStack.length > 0;
  }
  get canRedo(): boolean {
    return this.redoStack.length > 0;
  }
}
