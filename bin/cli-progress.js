// A progress bar on stderr: points done, rate and time left, redrawn in place on a terminal
// (from about a second into the run), or one line a second when stderr is a file or a pipe.

function clock(s) {
  if (!Number.isFinite(s)) return '--:--';
  const t = Math.round(s);
  const h = Math.floor(t / 3600);
  const m = Math.floor((t % 3600) / 60);
  const ss = String(t % 60).padStart(2, '0');
  return h > 0 ? `${h}:${String(m).padStart(2, '0')}:${ss}` : `${m}:${ss}`;
}

function rate(r) {
  return r >= 1e6 ? `${(r / 1e6).toFixed(2)}M` : r >= 1e3 ? `${(r / 1e3).toFixed(1)}k` : r.toFixed(0);
}

export class Progress {
  /** `mode`: 'off', 'auto' (a terminal, from about a second on) or 'on' (--progress: also a final line). */
  constructor(total, mode, stream = process.stderr) {
    this.total = total;
    this.stream = stream;
    this.tty = Boolean(stream.isTTY);
    this.mode = mode === 'auto' && !this.tty ? 'off' : mode;
    this.t0 = performance.now();
    this.last = -Infinity;
    this.drawn = false;
    this.done = 0;
  }

  line(done, final) {
    const s = (performance.now() - this.t0) / 1000;
    const r = s > 0 ? done / s : 0;
    const tail = final
      ? `${done}/${this.total} points · ${rate(r)} points/s · ${clock(s)}`
      : `${done}/${this.total} points · ${rate(r)} points/s · ${clock(r > 0 ? (this.total - done) / r : NaN)} left`;
    // 24 marks, fewer on a narrow terminal so that the line fits, none on a very narrow one.
    const cols = this.tty ? this.stream.columns || 80 : Infinity;
    const width = Math.min(24, cols - 1 - 'somigliana: [] '.length - tail.length);
    if (width < 8) return `somigliana: ${tail}`;
    const full = this.total > 0 ? Math.round((width * done) / this.total) : width;
    return `somigliana: [${'#'.repeat(full)}${'.'.repeat(width - full)}] ${tail}`;
  }

  update(done) {
    this.done = done;
    if (this.mode === 'off') return;
    const now = performance.now();
    if (now - this.t0 < 1000 || now - this.last < (this.tty ? 100 : 1000)) return;
    this.last = now;
    this.write(this.line(done, false));
  }

  write(text) {
    if (this.tty) {
      const cols = this.stream.columns || 80;
      this.stream.write(`\r${text.slice(0, cols - 1).padEnd(Math.min(cols - 1, text.length + 4))}`);
    } else this.stream.write(`${text}\n`);
    this.drawn = true;
  }

  /** The final line (when a bar was drawn, or always with --progress); ends the bar's line. */
  finish() {
    if (this.mode === 'off' || (!this.drawn && this.mode !== 'on')) return;
    this.write(this.line(this.done, true));
    if (this.tty) this.stream.write('\n');
  }

  /** Ends the bar's line without a final figure (before an error message). */
  abort() {
    if (this.tty && this.drawn) this.stream.write('\n');
  }
}
