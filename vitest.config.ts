import { defineConfig } from 'vitest/config';

// Node tests of the TypeScript API through the real wasm core, and of the CLI.
export default defineConfig({
  test: {
    root: '.',
    include: ['tests/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60_000,
    pool: 'forks',
  },
});
