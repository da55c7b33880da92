// Undo and redo of cage edits: the editor pushes the cage as it was before each finished edit.

/** Undo/redo of cage poses: snapshots before each committed edit. */
export class History {
  private undoStack: Float64Array[] = [];
  private redoStack: Float64Array[] = [];
  private limit = 200;

  /** Records `before` as the state to go back to; clears redo. */
  push(before: Float64Array): void {
    this.undoStack.push(Float64Array.from(before));
    if (this.undoStack.length > this.limit) this.undoStack.shift();
    this.redoStack = [];
  }

  undo(current: Float64Array): Float64Array | null {
    const prev = this.undoStack.pop();
    if (!prev) return null;
    this.redoStack.push(Float64Array.from(current));
    return prev;
  }

  redo(current: Float64Array): Float64Array | null {
    const next = this.redoStack.pop();
    if (!next) return null;
    this.undoStack.push(Float64Array.from(current));
    return next;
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
