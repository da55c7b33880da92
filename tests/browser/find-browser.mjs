// Finds the Chromium or Chrome that the browser tests drive (playwright never downloads one):
//
//   1. $CHROMIUM, when set (it must name an executable file);
//   2. the usual system locations (/usr/bin/chromium, …, /snap/bin/chromium; the macOS and
//      Windows application folders);
//   3. chromium, chromium-browser, google-chrome, google-chrome-stable on $PATH.
//
// With none of them, as root on a Debian-like system with apt-get, it installs Debian's
// `chromium` (saying so first); otherwise it stops with one line saying what to install and how
// to point the tests at it. `decide` holds the decision and takes every fact about the machine
// as an argument, so that its unit test (find-browser.test.ts) never looks at the real system.
import { execFileSync } from 'node:child_process';
import { accessSync, constants, statSync } from 'node:fs';
import { posix, win32 } from 'node:path';
import { pathToFileURL } from 'node:url';

/** Fixed install locations, per `process.platform`, in the order they are tried. */
export const LOCATIONS = {
  linux: ['/usr/bin/chromium', '/usr/bin/chromium-browser', '/usr/bin/google-chrome', '/usr/bin/google-chrome-stable', '/snap/bin/chromium'],
  darwin: ['/Applications/Chromium.app/Contents/MacOS/Chromium', '/Applications/Google Chrome.app/Contents/MacOS/Google Chrome'],
  win32: ['C:\\Program Files\\Google\\Chrome\\Application\\chrome.exe', 'C:\\Program Files (x86)\\Google\\Chrome\\Application\\chrome.exe'],
};

/** Executable names looked up on $PATH after the fixed locations. */
export const PATH_NAMES = ['chromium', 'chromium-browser', 'google-chrome', 'google-chrome-stable'];

/** What `ensureBrowser` runs on a Debian-like system as root when no browser is found. */
export const APT_INSTALL = [
  ['apt-get', 'update', '-qq'],
  ['apt-get', 'install', '-y', '-qq', 'chromium'],
];

const NOT_FOUND =
  'no Chromium or Chrome found for the browser tests: install one (Debian/Ubuntu: apt-get install chromium; or Google Chrome) ' +
  'or point the tests at it with CHROMIUM=/path/to/chromium';

/**
 * @typedef {object} Facts  What `decide` knows about the machine.
 * @property {Record<string, string | undefined>} env  The environment (CHROMIUM, PATH).
 * @property {string} platform  `process.platform`.
 * @property {boolean} isRoot  Whether the user is root (uid 0).
 * @property {(path: string) => boolean} isExecutable  Whether `path` is an executable regular file.
 * @property {(path: string) => boolean} exists  Whether `path` exists.
 */

/**
 * Where the browser is, or what to do without one.
 * @param {Facts} facts
 * @returns {{ action: 'use', path: string, source: string } | { action: 'install', commands: string[][], message: string } | { action: 'fail', message: string }}
 */
export function decide(facts) {
  const { env, platform, isRoot, isExecutable, exists } = facts;
  const chosen = env.CHROMIUM;
  if (chosen) {
    if (isExecutable(chosen)) return { action: 'use', path: chosen, source: 'CHROMIUM' };
    return { action: 'fail', message: `CHROMIUM=${chosen} is not an executable file: point CHROMIUM at a Chromium or Chrome binary, or unset it to search the usual locations` };
  }
  for (const path of LOCATIONS[platform] ?? []) {
    if (isExecutable(path)) return { action: 'use', path, source: 'system location' };
  }
  const sep = platform === 'win32' ? ';' : ':';
  const dirs = (env.PATH ?? '').split(sep).filter(Boolean);
  const suffix = platform === 'win32' ? '.exe' : '';
  const { join } = platform === 'win32' ? win32 : posix;
  for (const name of PATH_NAMES) {
    for (const dir of dirs) {
      const path = join(dir, name + suffix);
      if (isExecutable(path)) return { action: 'use', path, source: 'PATH' };
    }
  }
  const apt = dirs.some((dir) => isExecutable(join(dir, 'apt-get')));
  if (platform === 'linux' && isRoot && exists('/etc/debian_version') && apt) {
    return {
      action: 'install',
      commands: APT_INSTALL,
      message: "no Chromium or Chrome found: installing Debian's chromium for the browser tests (apt-get update && apt-get install -y chromium)",
    };
  }
  return { action: 'fail', message: NOT_FOUND };
}

/** The facts of this machine. */
export function systemFacts() {
  return {
    env: process.env,
    platform: process.platform,
    isRoot: typeof process.getuid === 'function' && process.getuid() === 0,
    isExecutable: (path) => {
      try {
        if (!statSync(path).isFile()) return false;
        accessSync(path, constants.X_OK);
        return true;
      } catch {
        return false;
      }
    },
    exists: (path) => {
      try {
        statSync(path);
        return true;
      } catch {
        return false;
      }
    },
  };
}

/** A browser that could not be found or installed; its message is one line. */
export class BrowserNotFoundError extends Error {
  constructor(message) {
    super(message);
    this.name = 'BrowserNotFoundError';
  }
}

/** Runs one install command, quietly; throws a one-line BrowserNotFoundError when it fails. */
function runQuietly(argv) {
  try {
    execFileSync(argv[0], argv.slice(1), { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' } });
  } catch (e) {
    const out = `${e.stderr ?? ''}${e.stdout ?? ''}`.trim().split('\n').filter(Boolean);
    const last = out[out.length - 1] ?? e.message;
    throw new BrowserNotFoundError(`${argv.join(' ')} failed (${e.status ?? e.code}): ${last}; ${NOT_FOUND}`);
  }
}

/**
 * The path of the browser to drive, installing Debian's chromium when `decide` says so (one line
 * on stderr first). Throws BrowserNotFoundError (one line) when there is none.
 * @param {{ facts?: Facts, run?: (argv: string[]) => void, say?: (line: string) => void }} [options]
 * @returns {string}
 */
export function ensureBrowser(options = {}) {
  const facts = options.facts ?? systemFacts();
  const run = options.run ?? runQuietly;
  const say = options.say ?? ((line) => process.stderr.write(`${line}\n`));
  let d = decide(facts);
  if (d.action === 'install') {
    say(d.message);
    for (const argv of d.commands) run(argv);
    d = decide(facts);
    if (d.action !== 'use') throw new BrowserNotFoundError(`apt-get installed chromium but no browser is found afterwards; ${NOT_FOUND}`);
  }
  if (d.action === 'fail') throw new BrowserNotFoundError(d.message);
  return d.path;
}

// `node tests/browser/find-browser.mjs` prints the path, or the one-line reason and exits 1;
// `--dry-run` prints the decision without installing anything.
if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  if (process.argv.includes('--dry-run')) {
    process.stdout.write(`${JSON.stringify(decide(systemFacts()))}\n`);
  } else {
    try {
      process.stdout.write(`${ensureBrowser()}\n`);
    } catch (e) {
      process.stderr.write(`${e.message}\n`);
      process.exitCode = 1;
    }
  }
}
