// Where the browser's CPU time goes (Linux): every Chromium process's threads read from /proc, summed per
// process type (browser, renderer, gpu-process, utility, ...) and thread name (CrRendererMain,
// DedicatedWorker thread, Compositor, VizCompositorThread, ...). Two snapshots give the cores each used in
// between: which threads the page's models share the machine with.
import { readdirSync, readFileSync } from "node:fs";

const TICKS_PER_S = 100; // USER_HZ: Linux reports utime and stime in 1/100 s

/**
 * A process's type from its command line (`--type=renderer`; none: the browser process). Chromium rewrites
 * its children's titles, so the arguments may come back as one string: the flag is looked for anywhere.
 */
function processType(pid) {
  const commandLine = readFileSync(`/proc/${pid}/cmdline`, "utf8").replaceAll("\0", " ");
  if (!/^\S*chrom/i.test(commandLine)) return undefined;
  return commandLine.match(/--type=([a-z-]+)/)?.[1] ?? "browser";
}

/** A thread's name and CPU ticks from its `stat` (the name sits in parentheses and may hold spaces). */
function threadTicks(pid, tid) {
  const stat = readFileSync(`/proc/${pid}/task/${tid}/stat`, "utf8");
  const close = stat.lastIndexOf(")");
  const name = stat.slice(stat.indexOf("(") + 1, close).replace(/[0-9]+$/, "").trim();
  const fields = stat.slice(close + 2).split(" ");
  // After the name: state (index 0), ..., utime (index 11), stime (index 12).
  return { name, ticks: Number(fields[11]) + Number(fields[12]) };
}

/** CPU ticks per "type/thread name", and per thread id (threads that come and go are kept apart). */
export function snapshot() {
  const threads = new Map();
  for (const entry of readdirSync("/proc")) {
    if (!/^[0-9]+$/.test(entry)) continue;
    try {
      const type = processType(entry);
      if (!type) continue;
      for (const tid of readdirSync(`/proc/${entry}/task`)) {
        const { name, ticks } = threadTicks(entry, tid);
        threads.set(tid, { key: `${type}/${name}`, ticks });
      }
    } catch {
      // The process or thread ended while being read.
    }
  }
  return { at: process.hrtime.bigint(), threads };
}

/** Cores used between two snapshots per "type/thread name", largest first (threads new since `before` count whole). */
export function coresBetween(before, after) {
  const seconds = Number(after.at - before.at) / 1e9;
  const byKey = new Map();
  for (const [tid, { key, ticks }] of after.threads) {
    const used = ticks - (before.threads.get(tid)?.ticks ?? 0);
    byKey.set(key, (byKey.get(key) ?? 0) + used / TICKS_PER_S / seconds);
  }
  return [...byKey].filter(([, cores]) => cores >= 0.005).sort((a, b) => b[1] - a[1]);
}
