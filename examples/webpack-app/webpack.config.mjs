// webpack 5, no loaders and no plugins: the package's `new URL('….wasm', import.meta.url)` is
// emitted as an asset by webpack's defaults (asset modules, `module.parser.javascript.url`).
// Serve this folder: index.html and inline.html load dist/main.js and dist/inline.js.
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));

export default {
  mode: 'production',
  context: here,
  entry: { main: './src/main.js', inline: './src/inline.js' },
  output: { path: join(here, 'dist'), filename: '[name].js', clean: true },
  // The inlined entry carries the wasm as base64 (about 4/3 of the .wasm, which now includes the
  // cage generator, serialization and the GPU coefficients): above webpack's default 244 KiB
  // size hint, by design.
  performance: { maxAssetSize: 1024 * 1024, maxEntrypointSize: 1024 * 1024 },
};
