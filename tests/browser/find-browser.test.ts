// The browser finder's decisions on made-up machines: which browser it picks, when it installs
// Debian's chromium, and what it says when it can do neither. Nothing here looks at or changes
// the real system: every fact is injected.
import { describe, expect, it } from 'vitest';
import { APT_INSTALL, BrowserNotFoundError, decide, ensureBrowser, type Facts } from './find-browser.mjs';

/** A Linux machine whose executables are `bins` and whose other files are `files`. */
function machine(over: Partial<Facts> & { bins?: string[]; files?: string[] } = {}): Facts {
  const bins = new Set(over.bins ?? []);
  const files = new Set([...(over.files ?? []), ...bins]);
  return {
    env: over.env ?? { PATH: '/usr/local/bin:/usr/bin:/bin' },
    platform: over.platform ?? 'linux',
    isRoot: over.isRoot ?? false,
    isExecutable: (p) => bins.has(p),
    exists: (p) => files.has(p),
  };
}

const debianRoot = { isRoot: true, bins: ['/usr/bin/apt-get'], files: ['/etc/debian_version'] };

describe('decide', () => {
  it('uses $CHROMIUM when it names an executable, before any system browser', () => {
    const d = decide(machine({ env: { CHROMIUM: '/opt/c/chrome', PATH: '/usr/bin' }, bins: ['/opt/c/chrome', '/usr/bin/chromium'] }));
    expect(d).toEqual({ action: 'use', path: '/opt/c/chrome', source: 'CHROMIUM' });
  });

  it('refuses a $CHROMIUM that is not executable instead of silently using another browser', () => {
    const d = decide(machine({ env: { CHROMIUM: '/nowhere/chromium', PATH: '/usr/bin' }, bins: ['/usr/bin/chromium'], isRoot: true }));
    expect(d.action).toBe('fail');
    expect(d.action === 'fail' && d.message).toMatch(/^CHROMIUM=\/nowhere\/chromium is not an executable file/);
  });

  it('tries the system locations in order: chromium before google-chrome, /snap last', () => {
    expect(decide(machine({ bins: ['/snap/bin/chromium', '/usr/bin/google-chrome', '/usr/bin/chromium'] }))).toMatchObject({ path: '/usr/bin/chromium' });
    expect(decide(machine({ bins: ['/snap/bin/chromium', '/usr/bin/google-chrome-stable'] }))).toMatchObject({ path: '/usr/bin/google-chrome-stable' });
    expect(decide(machine({ bins: ['/snap/bin/chromium'] }))).toEqual({ action: 'use', path: '/snap/bin/chromium', source: 'system location' });
  });

  it('looks the browser names up on $PATH after the fixed locations', () => {
    const d = decide(machine({ env: { PATH: '/home/u/bin:/opt/chrome' }, bins: ['/opt/chrome/google-chrome', '/home/u/bin/chromium-browser'] }));
    expect(d).toEqual({ action: 'use', path: '/home/u/bin/chromium-browser', source: 'PATH' });
    const win = decide(machine({ platform: 'win32', env: { PATH: 'C:\\tools;C:\\bin' }, bins: ['C:\\bin\\chromium.exe'] }));
    expect(win).toEqual({ action: 'use', path: 'C:\\bin\\chromium.exe', source: 'PATH' });
  });

  it('knows the macOS application folders', () => {
    const chrome = '/Applications/Google Chrome.app/Contents/MacOS/Google Chrome';
    expect(decide(machine({ platform: 'darwin', bins: [chrome] }))).toMatchObject({ path: chrome });
  });

  it("installs Debian's chromium as root on a Debian-like system with apt-get, and says so", () => {
    const d = decide(machine(debianRoot));
    expect(d.action).toBe('install');
    if (d.action !== 'install') return;
    expect(d.commands).toEqual(APT_INSTALL);
    expect(d.commands.map((c) => c.slice(0, 2).join(' '))).toEqual(['apt-get update', 'apt-get install']);
    expect(d.commands[1]).toContain('-y');
    expect(d.commands[1]).toContain('chromium');
    expect(d.message).toMatch(/installing Debian's chromium/);
    expect(d.message).not.toMatch(/\n/);
  });

  it('fails with one line naming what to install and CHROMIUM=… without root, Debian, apt-get or Linux', () => {
    for (const m of [
      machine({ ...debianRoot, isRoot: false }),
      machine({ ...debianRoot, files: [] }),
      machine({ ...debianRoot, bins: [] }),
      machine({ ...debianRoot, platform: 'darwin' }),
      machine({ ...debianRoot, env: {} }),
    ]) {
      const d = decide(m);
      expect(d.action).toBe('fail');
      if (d.action !== 'fail') continue;
      expect(d.message).not.toMatch(/\n/);
      expect(d.message).toMatch(/apt-get install chromium/);
      expect(d.message).toMatch(/CHROMIUM=\/path\/to\/chromium/);
    }
  });
});

describe('ensureBrowser', () => {
  it('returns the found path without running anything', () => {
    const ran: string[][] = [];
    const path = ensureBrowser({ facts: machine({ bins: ['/usr/bin/chromium'] }), run: (a) => void ran.push(a), say: () => {} });
    expect(path).toBe('/usr/bin/chromium');
    expect(ran).toEqual([]);
  });

  it('says one line, runs apt-get update then install, and uses the chromium it installed', () => {
    const bins = new Set(['/usr/bin/apt-get']);
    const facts: Facts = { ...machine(debianRoot), isExecutable: (p) => bins.has(p) };
    const ran: string[][] = [];
    const said: string[] = [];
    const path = ensureBrowser({
      facts,
      run: (argv) => {
        ran.push(argv);
        if (argv.includes('install')) bins.add('/usr/bin/chromium');
      },
      say: (line) => void said.push(line),
    });
    expect(path).toBe('/usr/bin/chromium');
    expect(ran).toEqual(APT_INSTALL);
    expect(said).toHaveLength(1);
    expect(said[0]).toMatch(/installing Debian's chromium/);
  });

  it('throws a one-line BrowserNotFoundError when the install leaves no browser, or none can be installed', () => {
    const quiet = { run: () => {}, say: () => {} };
    expect(() => ensureBrowser({ facts: machine(debianRoot), ...quiet })).toThrow(BrowserNotFoundError);
    expect(() => ensureBrowser({ facts: machine(debianRoot), ...quiet })).toThrow(/no browser is found afterwards/);
    let ran = 0;
    const err = (() => {
      try {
        ensureBrowser({ facts: machine({ isRoot: false }), run: () => void ran++, say: () => {} });
      } catch (e) {
        return e as Error;
      }
      return null;
    })();
    expect(err).toBeInstanceOf(BrowserNotFoundError);
    expect(err?.message).not.toMatch(/\n/);
    expect(ran).toBe(0);
  });
});
