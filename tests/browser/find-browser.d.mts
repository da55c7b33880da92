export interface Facts {
  env: Record<string, string | undefined>;
  platform: string;
  isRoot: boolean;
  isExecutable: (path: string) => boolean;
  exists: (path: string) => boolean;
}
export type Decision =
  | { action: 'use'; path: string; source: string }
  | { action: 'install'; commands: string[][]; message: string }
  | { action: 'fail'; message: string };
export declare const LOCATIONS: Record<string, string[]>;
export declare const PATH_NAMES: string[];
export declare const APT_INSTALL: string[][];
export declare function decide(facts: Facts): Decision;
export declare function systemFacts(): Facts;
export declare class BrowserNotFoundError extends Error {}
export declare function ensureBrowser(options?: { facts?: Facts; run?: (argv: string[]) => void; say?: (line: string) => void }): string;
