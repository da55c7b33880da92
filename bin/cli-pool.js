// The worker threads of `somigliana deform --threads N` (cli-worker.js), with nothing but Node's
// own modules imported here, so that the command's entry can start them before it loads the rest.
import { availableParallelism } from 'node:os';
import { MessageChannel, Worker, receiveMessageOnPort } from 'node:worker_threads';

/**
 * Worker threads started first thing (`prestart`, before the CLI's modules and the library are
 * loaded), so that their Node start and library import overlap those and the reading of the
 * inputs here; `setup` then hands them the compiled module and the cage. Each sends its results
 * through a port of its own, which this thread can also read while it is busy (`receive`,
 * during the mesh read). `handlers` ({ message(worker, m), fail(error) }) are set once chunks
 * are given out, and a failure before that is kept in `early`.
 */
export class Pool {
  constructor(count, libUrl) {
    this.handlers = null;
    this.early = null;
    this.closed = false;
    this.stopped = new Set();
    this.workers = Array.from({ length: count }, () => {
      const w = new Worker(new URL('./cli-worker.js', import.meta.url), { workerData: { lib: libUrl } });
      w.on('error', (e) => this.fail(new Error(`a worker thread failed: ${e.message}`)));
      w.on('exit', (code) => {
        if (!this.closed && !this.stopped.has(w) && code !== 0) this.fail(new Error(`a worker thread stopped (exit code ${code})`));
      });
      return w;
    });
    this.ports = new Map();
  }

  /** Gives every worker the wasm module, the chunk engine's spec (cli-engine.js) and its result port. */
  setup(module, spec) {
    for (const w of this.workers) {
      const { port1, port2 } = new MessageChannel();
      port1.on('message', (m) => this.handlers?.message(w, m));
      this.ports.set(w, port1);
      w.postMessage({ setup: { module, spec, results: port2 } }, [port2]);
    }
  }

  /** Hands the results that have arrived to `handlers` now (this thread being busy). */
  receive() {
    for (const [w, port] of this.ports) {
      for (let m = receiveMessageOnPort(port); m; m = receiveMessageOnPort(port)) this.handlers?.message(w, m.message);
    }
  }

  fail(e) {
    if (this.handlers) this.handlers.fail(e);
    else this.early ??= e;
  }

  /** Stops the workers after the first `keep`. */
  retire(keep) {
    for (const w of this.workers.slice(keep)) {
      this.stopped.add(w);
      this.ports.get(w)?.close();
      this.ports.delete(w);
      w.terminate();
    }
    this.workers = this.workers.slice(0, keep);
  }

  close() {
    this.closed = true;
    for (const port of this.ports.values()) port.close();
    for (const w of this.workers) w.terminate();
  }
}

/**
 * The workers of a `deform` command line (`argv` after the program name), started before anything
 * else is loaded; null for another command or one thread. Only `--threads` is looked at, and only
 * a value that the full parse accepts; a command line it then refuses stops them with the process.
 */
export function prestart(argv, libUrl) {
  if (argv[0] !== 'deform') return null;
  let value;
  for (let i = 1; i < argv.length; i++) {
    if (argv[i] === '--threads') value = argv[i + 1];
    else if (argv[i].startsWith('--threads=')) value = argv[i].slice('--threads='.length);
  }
  const threads = value === undefined ? availableParallelism() : /^\d+$/.test(value.trim()) ? Number(value) : 0;
  return threads > 1 && threads <= 256 ? new Pool(threads - 1, libUrl) : null;
}
