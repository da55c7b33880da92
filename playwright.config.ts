// The page tests (tests/browser/*.spec.*): the demo pages served by vite, and the npm package's
// examples built with vite and webpack, in headless Chromium. Playwright drives the system
// browser that tests/browser/find-browser.mjs finds ($CHROMIUM, the usual locations, or Debian's
// chromium installed as root); it never downloads one.
//
//   npm run test:browser [-- file or title filter]      (npm test runs it last)
import { defineConfig } from '@playwright/test';
import { availableParallelism } from 'node:os';
import { CHROMIUM_ARGS } from './tests/browser/chromium.mjs';
import { ensureBrowser } from './tests/browser/find-browser.mjs';

process.env.PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD = '1';
let executablePath = '';
try {
  executablePath = ensureBrowser();
} catch (e) {
  process.stderr.write(`${(e as Error).message}\n`);
  process.exit(1);
}
process.env.CHROMIUM = executablePath;

export default defineConfig({
  testDir: 'tests/browser',
  testMatch: '*.spec.{mjs,ts}',
  outputDir: 'test-results/playwright',
  // Each file is one serial story on one page (SwiftShader WebGL is slow: generous limits).
  timeout: 180_000,
  expect: { timeout: 20_000 },
  fullyParallel: false,
  // The three files in parallel where the cores allow; one at a time on a small machine.
  workers: availableParallelism() >= 6 ? 3 : 1,
  retries: 0,
  forbidOnly: true,
  reporter: [['list'], ['json', { outputFile: 'test-results/playwright.json' }]],
  use: {
    browserName: 'chromium',
    headless: true,
    launchOptions: { executablePath, args: CHROMIUM_ARGS },
    trace: 'off',
  },
  // The demo pages: vite on a port of the system's choosing; the URL it prints becomes
  // $SOMIGLIANA_BASE_URL for the tests. Playwright stops it (its process group) at the end.
  webServer: {
    command: 'node_modules/.bin/vite --config tests/browser/vite.config.mjs --port 0 --strictPort --bypass-lock --host 127.0.0.1',
    env: { NO_COLOR: '1', FORCE_COLOR: '0' },
    wait: { stdout: /Local:\s+(?<somigliana_base_url>http:\/\/127\.0\.0\.1:\d+\/)/ },
    timeout: 60_000,
    gracefulShutdown: { signal: 'SIGTERM', timeout: 5000 },
  },
});
