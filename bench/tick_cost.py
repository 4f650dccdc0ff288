#!/usr/bin/env python3
# Where a distributed tick's CPU goes: per-thread CPU time and context switches of every herd
# process over a window of a running run, and the RTPS submessages on the loopback by kind.
#
# Usage (bench/tick_cost.sh calls it):
#   tick_cost.py threads SECONDS RUN_DIR OUT.json sample every herd-* process's threads
#   tick_cost.py messages SECONDS OUT.json        count RTPS submessages on lo (root, UDP runs)
#   tick_cost.py report RUN_DIR THREADS.json [MESSAGES.json]   print one run's breakdown per tick
import collections
import json
import os
import socket
import struct
import sys
import time

PROCESSES = ("herd-world", "herd-sheep", "herd-sheepdog")
# Linux x86-64 syscall numbers a Fast DDS thread blocks in, to tell the threads apart (2.9.1
# names none of them).
SYSCALLS = {"45": "recvfrom", "202": "futex", "230": "clock_nanosleep", "35": "nanosleep", "7": "poll"}
FUTEX_PRIVATE = 128


def read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return None


def udp_ports():
    """Socket inode -> local UDP port, from /proc/net/udp."""
    ports = {}
    for line in (read("/proc/net/udp") or "").splitlines()[1:]:
        cols = line.split()
        if len(cols) > 9:
            ports[cols[9]] = int(cols[1].split(":")[1], 16)
    return ports


def blocked_in(pid, tid, ports):
    """What the thread waits in now: 'recvfrom :PORT', 'futex (shared)' (a shared-memory port),
    'futex', 'nanosleep', or 'running'."""
    text = read(f"/proc/{pid}/task/{tid}/syscall")
    if not text or text.startswith("running") or text.startswith("-1"):
        return "running"
    cols = text.split()
    name = SYSCALLS.get(cols[0], "syscall " + cols[0])
    if name == "recvfrom":
        try:
            link = os.readlink(f"/proc/{pid}/fd/{int(cols[1], 16)}")
        except OSError:
            link = ""
        inode = link[len("socket:["):-1] if link.startswith("socket:[") else ""
        return f"recvfrom :{ports.get(inode, '?')}"
    if name == "futex":
        return "futex" if int(cols[2], 16) & FUTEX_PRIVATE else "futex (shared)"
    return name


def process_name(pid):
    comm = (read(f"/proc/{pid}/comm") or "").strip()
    if comm not in PROCESSES:
        return None
    argv = (read(f"/proc/{pid}/cmdline") or "").split("\0")
    if "--id" in argv and argv.index("--id") + 1 < len(argv):
        return f"sheep-{argv[argv.index('--id') + 1]}"
    return comm[len("herd-"):]


def thread_counters(pid, tid):
    status = read(f"/proc/{pid}/task/{tid}/status")
    stat = read(f"/proc/{pid}/task/{tid}/stat")
    if not status or not stat:
        return None
    fields = dict(line.split(":", 1) for line in status.splitlines() if ":" in line)
    # schedstat's time on the CPU is in nanoseconds; stat's utime + stime in clock ticks (10 ms)
    # would round a thread that wakes often for a few microseconds down to nothing.
    schedstat = read(f"/proc/{pid}/task/{tid}/schedstat")
    if schedstat:
        cpu_s = int(schedstat.split()[0]) / 1e9
    else:
        after = stat.rsplit(")", 1)[1].split()
        cpu_s = (int(after[11]) + int(after[12])) / os.sysconf("SC_CLK_TCK")
    return {"voluntary": int(fields["voluntary_ctxt_switches"]), "involuntary": int(fields["nonvoluntary_ctxt_switches"]),
            "cpu_s": cpu_s}


def snapshot(ports, waits):
    out = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        name = process_name(pid)
        if not name:
            continue
        for tid in os.listdir(f"/proc/{pid}/task") if os.path.isdir(f"/proc/{pid}/task") else []:
            c = thread_counters(pid, tid)
            if c:
                key = f"{name}/{int(tid) - int(pid)}"
                out[key] = c
                waits[key][blocked_in(pid, tid, ports)] += 1
    return out


def last_tick(run_dir):
    """The tick of the last whole line of the run's latency.csv (written as the world ticks, in
    blocks of a few kB), or None."""
    try:
        with open(os.path.join(run_dir, "latency.csv"), "rb") as f:
            f.seek(0, os.SEEK_END)
            f.seek(max(0, f.tell() - 4096))
            lines = f.read().split(b"\n")[:-1]
        return int(lines[-1].split(b",")[0]) if lines else None
    except (OSError, ValueError):
        return None


def sample_threads(seconds, run_dir, path):
    """Counters at the start and the end of the window; what each thread waits in, sampled 20
    times a second in between; the ticks the world made meanwhile."""
    ports, waits = udp_ports(), collections.defaultdict(collections.Counter)
    first, start, tick0 = snapshot(ports, waits), time.time(), last_tick(run_dir)
    while time.time() - start < seconds:
        time.sleep(0.05)
        snapshot(ports, waits)
    last, window, tick1 = snapshot(ports, waits), time.time() - start, last_tick(run_dir)
    threads = {}
    for key, c in last.items():
        if key in first:
            d = {field: c[field] - first[key][field] for field in c}
            blocked = [w for w, _ in waits[key].most_common() if w != "running"]
            d["waits_in"] = blocked[0] if blocked else "running"
            threads[key] = d
    ticks = tick1 - tick0 if tick0 is not None and tick1 is not None and tick1 > tick0 else None
    write_json(path, {"window_s": window, "ticks": ticks, "threads": threads})


# RTPS submessage ids (RTPS 2.3, 9.4.5.1.1) and how to read the entity ids each one carries.
DATA, HEARTBEAT, ACKNACK, GAP = 0x15, 0x07, 0x06, 0x08


def is_builtin(entity_id):
    return entity_id[3] & 0xC0 == 0xC0


def submessages(frame):
    """(id, flags, body) of each submessage of an RTPS datagram in an Ethernet frame on lo."""
    if len(frame) < 62 or frame[12:14] != b"\x08\x00" or frame[23] != 17:
        return
    p = 14 + (frame[14] & 15) * 4 + 8
    if frame[p:p + 4] != b"RTPS":
        return
    q = p + 20
    while q + 4 <= len(frame):
        sid, flags = frame[q], frame[q + 1]
        length = struct.unpack("<H" if flags & 1 else ">H", frame[q + 2:q + 4])[0]
        yield sid, flags, frame[q + 4:q + 4 + length if length else len(frame)], frame[p + 8:p + 20]
        if length == 0:
            return
        q += 4 + length


def classify(sid, flags, body, prefix, seen):
    """The kind of a user-topic submessage, or None (builtin discovery traffic, INFO_*)."""
    order = "<" if flags & 1 else ">"
    if sid == DATA and len(body) >= 20 and not is_builtin(body[8:12]):
        key = (prefix, body[8:12], body[12:20])
        kind = "DATA resent" if key in seen else "DATA"
        seen.add(key)
        return kind
    if sid in (HEARTBEAT, ACKNACK, GAP) and len(body) >= 8 and not is_builtin(body[4:8]):
        if sid == HEARTBEAT:
            return "HEARTBEAT final" if flags & 2 else "HEARTBEAT asking for an ACKNACK"
        if sid == GAP:
            return "GAP"
        bits = struct.unpack(order + "I", body[16:20])[0] if len(body) >= 20 else 0
        return "ACKNACK with a NACK" if bits else "ACKNACK positive"
    return None


def count_messages(seconds, path):
    """Every RTPS datagram that enters lo in the window, once (not again as it leaves)."""
    sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 16 << 20)
    sock.bind(("lo", 0))
    sock.settimeout(0.2)
    counts, seen, datagrams = collections.Counter(), set(), 0
    start = time.time()
    while time.time() - start < seconds:
        try:
            frame, address = sock.recvfrom(65535)
        except socket.timeout:
            continue
        if address[2] == socket.PACKET_OUTGOING:
            continue
        for sid, flags, body, prefix in submessages(frame):
            kind = classify(sid, flags, body, prefix, seen)
            if kind:
                counts[kind] += 1
        datagrams += 1
    write_json(path, {"window_s": time.time() - start, "datagrams": datagrams, "submessages": dict(counts)})


def write_json(path, value):
    tmp = path + ".tmp"
    try:
        with open(tmp, "w") as f:
            json.dump(value, f, indent=1)
        os.replace(tmp, path)
    except OSError as e:
        sys.exit(f"tick_cost: cannot write {path}: {e}")


def load_json(path, what):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"tick_cost: {what} {path}: {e}")


def per_tick_rate(summary):
    ticks, wall = summary.get("ticks") or 0, summary.get("wall_time_s") or 0
    if ticks <= 0 or wall <= 0:
        sys.exit("tick_cost: summary.json has no ticks or wall_time_s: the run did not tick")
    return ticks / wall


# What a thread that waits in this is, in Fast DDS 2.9.1: its receive threads block in recvfrom
# (UDP) or on a semaphore in shared memory; its event thread (heartbeats, repairs, leases) and
# its few helpers on a condition variable.
ROLES = {"recvfrom": "UDP receive", "futex (shared)": "shm receive", "futex": "event, helpers"}


def report_threads(threads, ticks, agents):
    """One row per thread role: the process kind, where its threads wait, their sum per tick."""
    rows = collections.defaultdict(lambda: [0, 0.0, 0.0, 0.0])
    for key, t in threads.items():
        process = key.split("/")[0]
        kind = "sheep" if process.startswith("sheep-") else process
        role = "main" if key.endswith("/0") else ROLES.get(t["waits_in"].split(" :")[0], t["waits_in"])
        r = rows[(kind, role)]
        r[0] += 1
        r[1] += t["voluntary"]
        r[2] += t["involuntary"]
        r[3] += t["cpu_s"]
    print("%-9s %-16s %8s %12s %12s %12s" % ("process", "thread waits in", "threads", "vol cs/tick",
                                              "invol cs/tick", "CPU us/tick"))
    for (kind, role), (n, vol, invol, cpu) in sorted(rows.items(), key=lambda kv: -kv[1][3]):
        if vol + invol == 0 and cpu == 0:
            continue
        print("%-9s %-16s %8d %12.2f %12.2f %12.1f" % (kind, role, n, vol / ticks, invol / ticks, cpu / ticks * 1e6))
    total = [sum(r[i] for r in rows.values()) for i in (1, 2, 3)]
    print("all threads: %.1f voluntary + %.1f involuntary context switches and %.0f us of CPU per tick "
          "(%.2f voluntary per agent and tick)" % (total[0] / ticks, total[1] / ticks, total[2] / ticks * 1e6,
                                                   total[0] / ticks / agents))


def report_messages(messages, agents):
    """Per agent and tick, counted against the DATA: every agent and tick is one observation and
    one command, so a packet socket that misses datagrams under load misses all kinds alike."""
    counts = messages["submessages"]
    data = counts.get("DATA", 0)
    print("RTPS submessages of the user topics, per agent and tick (%d datagrams in %.1f s; 2 DATA per agent "
          "and tick, the observation and the command):" % (messages["datagrams"], messages["window_s"]))
    if data == 0:
        print("  no DATA seen: not a UDP run, or the window missed the ticks")
        return
    for kind, n in sorted(counts.items()):
        print("  %-32s %7.3f" % (kind, 2.0 * n / data))


def report(run_dir, threads_path, messages_path=None):
    summary = load_json(os.path.join(run_dir, "summary.json"), "the run's summary")
    threads = load_json(threads_path, "the thread sample")
    rate, agents = per_tick_rate(summary), len(summary.get("agents") or {}) or 1
    print("run: %s, %d agents, transport %s, qos %s, discovery %s" % (summary.get("scenario"), agents,
          summary.get("transport"), summary.get("qos"), summary.get("discovery")))
    print("whole run: real-time factor %.2f, tick round trip p50 %.0f us, CPU %.3f ms and %.1f context switches "
          "per tick over all processes" % (summary.get("real_time_factor") or 0, summary["tick_rtt_us"]["p50"],
                                           summary.get("cpu_per_tick_ms") or 0,
                                           summary.get("context_switches_per_tick") or 0))
    ticks = threads.get("ticks")
    if ticks:
        print("window of %.1f s, %d ticks (from latency.csv):" % (threads["window_s"], ticks))
    else:
        ticks = threads["window_s"] * rate
        print("window of %.1f s, about %.0f ticks (the run's mean rate; latency.csv did not move):"
              % (threads["window_s"], ticks))
    report_threads(threads["threads"], ticks, agents)
    if messages_path:
        report_messages(load_json(messages_path, "the message count"), agents)


def main(argv):
    if len(argv) >= 5 and argv[1] == "threads":
        sample_threads(float(argv[2]), argv[3], argv[4])
    elif len(argv) >= 4 and argv[1] == "messages":
        count_messages(float(argv[2]), argv[3])
    elif len(argv) in (4, 5) and argv[1] == "report":
        report(*argv[2:])
    else:
        sys.exit("usage: tick_cost.py threads SECONDS RUN_DIR OUT.json | messages SECONDS OUT.json | "
                 "report RUN_DIR THREADS.json [MESSAGES.json]")


if __name__ == "__main__":
    main(sys.argv)
