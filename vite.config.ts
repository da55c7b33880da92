// Vite serves and builds the demo pages in web/demo. Each page is one HTML file plus one entry
// module that imports the library through its public entry (web/src/index.ts), as a user would.
// The wasm core is loaded by web/pkg/somigliana_core.js through
// `new URL('somigliana_core_bg.wasm', import.meta.url)`, which vite serves in dev and emits as
// an asset in a build without plugins.
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const repo = dirname(fileURLToPath(import.meta.url));
const demo = resolve(repo, 'web/demo');

/** The demo pages: the name of the built chunk → its HTML file. Add a page here. */
const pages: Record<string, string> = {
  index: resolve(demo, 'index.html'), // the 3D editor (the page people see first)
  '2d': resolve(demo, '2d.html'), // the minimal 2D page
  teach: resolve(demo, 'teach.html'), // the 2D teaching tool
};

export default defineConfig({
  root: demo,
  // Sample meshes and cages: /models/... is /public/models/... of the repository.
  publicDir: resolve(repo, 'public'),
  server: {
    port: 5173,
    strictPort: false,
    // The pages import web/src and web/pkg, which lie outside `root`.
    fs: { allow: [repo] },
  },
  preview: { port: 4173, strictPort: false },
  build: {
    outDir: resolve(repo, 'dist-demo'),
    emptyOutDir: true,
    target: 'es2022',
    rolldownOptions: { input: pages },
  },
});
