// What the browser benchmark (scripts/bench-browser.mjs) and its GPU section
// (scripts/bench-browser-gpu.mjs, also run alone) share: the cases, the vite server the pages
// come from, and the route that serves the case files to the pages.
import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

/**
 * The cases: the horse (../shared/data, skipped with a line through `say` when absent) and the
 * project's largest model (public/models/star), each with its files and the URLs the pages read
 * them from (`serveCases`).
 */
export function benchCases(root, say) {
  const cases = [];
  const horse = join(root, '..', 'shared', 'data', 'horse');
  if (existsSync(join(horse, 'horse.obj'))) {
    cases.push({ id: 'horse', name: 'horse (shared/data)', files: { mesh: join(horse, 'horse.obj'), cage: join(horse, 'bounding_meshb.obj'), pose: join(horse, 'deformed_bounding_mesh1b.obj') } });
  } else {
    say('(../shared/data/horse not found: the horse case is skipped)');
  }
  const models = join(root, 'public', 'models');
  cases.push({ id: 'star', name: 'star (public/models)', files: { mesh: join(models, 'star.obj'), cage: join(models, 'star.cage.obj'), pose: join(models, 'star.pose-bend.obj') } });
  for (const c of cases) c.urls = { mesh: `/bench-data/${c.id}/mesh.obj`, cage: `/bench-data/${c.id}/cage.obj`, pose: `/bench-data/${c.id}/pose.obj` };
  return cases;
}

/** Serves each case's files to the pages of browser context `context` under /bench-data/<id>/{mesh,cage,pose}.obj. */
export function serveCases(context, cases) {
  return context.route('**/bench-data/**', (route) => {
    const m = /\/bench-data\/([a-z0-9-]+)\/(mesh|cage|pose)\.obj$/.exec(new URL(route.request().url()).pathname);
    const c = m && cases.find((x) => x.id === m[1]);
    if (!c) return route.fulfill({ status: 404, body: 'no such case file' });
    return route.fulfill({ status: 200, contentType: 'text/plain', body: readFileSync(c.files[m[2]], 'utf8') });
  });
}

/**
 * Starts vite on 127.0.0.1 (a secure context, for WebGPU) with the page tests' config; resolves
 * to { url, close() }. Also stopped on exit, as startBuiltBench's folder is removed.
 */
export function startVite(root) {
  const args = ['--config', 'tests/browser/vite.config.mjs', '--port', '0', '--strictPort', '--bypass-lock', '--host', '127.0.0.1'];
  const child = spawn(join(root, 'node_modules', '.bin', 'vite'), args, { cwd: root, env: { ...process.env, NO_COLOR: '1', FORCE_COLOR: '0' }, stdio: ['ignore', 'pipe', 'pipe'] });
  const close = () => child.kill('SIGTERM');
  process.on('exit', close);
  return new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`vite did not start in 60 s:\n${out}`)), 60_000);
    const look = (chunk) => {
      out += chunk;
      const m = /Local:\s+(http:\/\/127\.0\.0\.1:\d+\/)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({ url: m[1], close });
      }
    };
    child.stdout.on('data', look);
    child.stderr.on('data', look);
    child.on('exit', (code) => reject(new Error(`vite exited (${code}):\n${out}`)));
  });
}

/**
 * Builds the pages of web/demo named in `pages` (e.g. ['bench', 'index'] for bench.html and
 * index.html) for production, as a deployed page ships them (the library and the pool's
 * worker each one bundled module), into a temporary folder, and serves them
 * with `vite preview` on 127.0.0.1; resolves to { url, close() }. The dev server instead loads
 * the worker as its source modules, revalidated on every start: a part of a worker's start-up
 * that no built page pays.
 */
export async function startBuiltBench(root, pages) {
  const { build, loadConfigFromFile, preview } = await import('vite');
  const { mkdtempSync, rmSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const outDir = mkdtempSync(join(tmpdir(), 'somigliana-bench-'));
  const loaded = await loadConfigFromFile({ command: 'build', mode: 'production' }, join(root, 'vite.config.ts'));
  const config = { ...loaded.config, configFile: false, logLevel: 'warn' };
  config.build = { ...config.build, outDir, emptyOutDir: true, rolldownOptions: { input: Object.fromEntries(pages.map((p) => [p, join(root, 'web', 'demo', `${p}.html`)])) } };
  // Removed on exit too (a failed run, or a close that does not settle, leaves nothing behind).
  const remove = () => rmSync(outDir, { recursive: true, force: true });
  process.on('exit', remove);
  await build(config);
  const server = await preview({ ...config, preview: { port: 0, strictPort: false, host: '127.0.0.1' } });
  const url = server.resolvedUrls?.local?.[0] ?? `http://127.0.0.1:${server.httpServer.address().port}/`;
  return {
    url,
    async close() {
      remove();
      await server.close();
    },
  };
}
