#!/usr/bin/env python3
"""Turns the RESULT lines collected by bench/run_all.sh (a .jsonl file) into the Markdown tables
of docs/performance.md.  usage: bench/results_to_md.py RESULTS.jsonl"""
import json
import sys


def f(x, digits=0):
    if x is None:
        return "–"
    return f"{x:.{digits}f}"


def main(path):
    runs = [json.loads(line) for line in open(path) if line.strip()]
    est = [r for r in runs if r["bench"] == "estimator"]
    lat = [r for r in runs if r["bench"] == "latency"]
    sca = [r for r in runs if r["bench"] == "scaling"]
    out = []
    if est:
        e = est[0]
        out += ["### Table 1 — estimator step against the minimal strapdown step (same run, CPU time)", "",
                "| | ns / sample | replay speed (× real time, 1 kHz) |", "|---|---|---|",
                f"| `DeviceEstimator::Step` (full) | {f(e['ns_per_sample'])} | {f(e['realtime_x'])} |",
                f"| minimal strapdown step (baseline) | {f(e['baseline_ns_per_sample'], 1)} | {f(e['baseline_realtime_x'])} |",
                f"| **ratio full / baseline** | **{f(e['ratio_vs_baseline'], 2)}** | |", "",
                f"Recording: {f(e['recording_s'], 1)} s, {e['samples']} samples; heap allocations per Step: "
                f"{e['allocs_per_sample']}.", ""]
        out += ["### Table 2 — cost growth: median window N and device count", "",
                "| bias.rest_window N | ns / sample (150 s rest) | bias Step (µs) | slowest Step (µs) | bias updates | still↔moving changes |",
                "|---|---|---|---|---|---|"]
        for n, v in e["rest_window_ns_per_sample"].items():
            out.append(f"| {n} | {f(v)} | {f(e['rest_window_bias_step_us'][n])} | "
                       f"{f(e['rest_window_max_step_us'][n])} | {f(e['rest_window_bias_updates'][n])} | "
                       f"{f(e['rest_window_transitions'][n])} |")
        out += ["", "| devices (interleaved, one thread) | ns / sample | heap / device (counted) | heap / device (mallinfo2) |",
                "|---|---|---|---|"]
        for n, v in e["devices_ns_per_sample"].items():
            out.append(f"| {n} | {f(v)} | {f(e['devices_heap_bytes_per_device'][n])} B | "
                       f"{f(e['devices_mallinfo_bytes_per_device'][n])} B |")
        out += ["", f"`sizeof(DeviceEstimator)` = {e['sizeof_estimator']} B (a pointer to its state).", ""]
    if lat:
        out += ["### Table 3 — sample-to-pose latency, service against the bare relay (same run, µs)", "",
                "| transport | rate | path | p50 | p90 | p99 | max | rate reached (Hz) |",
                "|---|---|---|---|---|---|---|---|"]
        for r in lat:
            rate = r.get("rate", r.get("rate_hz"))
            paths = [("service", ""), ("bare relay", "relay_"), ("relay + hand-off", "handoff_")]
            if "inline_p50_us" in r:
                paths.append(("service, step_on_receive", "inline_"))
            for label, p in paths:
                out.append(f"| {r['transport']} | {rate} | {label} | {f(r[p + 'p50_us'])} | {f(r[p + 'p90_us'])} | "
                           f"{f(r[p + 'p99_us'])} | {f(r[p + 'max_us'])} | {f(r[p + 'rate_achieved_hz'])} |")
            out.append(f"| | | **ratio service / relay** | **{f(r['ratio_p50'], 2)}** (≤ 1.10) | {f(r['ratio_p90'], 2)} | "
                       f"**{f(r['ratio_p99'], 2)}** (≤ 1.25) | {f(r['ratio_max'], 2)} | |")
            if "inline_ratio_p50" in r:
                out.append(f"| | | **ratio step_on_receive / relay** | **{f(r['inline_ratio_p50'], 2)}** | | "
                           f"**{f(r['inline_ratio_p99'], 2)}** | | |")
        out += ["", "Missing poses: " + ", ".join(
            f"{r['transport']}/{r.get('rate')}: {r['missing']}/{r['relay_missing']}/{r['handoff_missing']}" for r in lat)
            + " (service/relay/hand-off); shared-memory files left: "
            + ", ".join(str(r["shm_files_left"]) for r in lat) + "; 1-min load before→after: "
            + ", ".join(f"{f(r['load1_before'], 1)}→{f(r['load1_after'], 1)}" for r in lat) + ".", ""]
    if sca:
        out += ["### Table 4 — device scaling at 1 kHz per device (shared memory)", "",
                "| target | input | poses | largest N, zero loss over 30 s | first failure (why) | CPU at that N (% of a core) | bench process CPU | RSS growth / device |",
                "|---|---|---|---|---|---|---|---|"]
        for r in sca:
            inp = "single readings" if r["batch"] == 1 else f"batches of {r['batch']}"
            poses = "one per reading" if r["pose_rate_hz"] == 0 else f"{f(r['pose_rate_hz'])} Hz per device"
            ff = f"{r.get('first_failure_devices', '–')} ({r.get('first_failure_why', '')})"
            out.append(f"| {r.get('target', 'service')} | {inp} | {poses} | **{r['max_devices_zero_loss']}** | {ff} | "
                       f"{f(r.get('service_cpu_pct'))} | {f(r.get('bench_cpu_pct'))} | "
                       f"{f((r.get('rss_per_device_bytes') or 0) / 1024)} KiB |")
        out += ["", "Every point of the searches (N, seconds, pass, service CPU %, queue high water):", ""]
        for r in sca:
            pts = "; ".join(f"{p['devices']}/{f(p['duration_s'])}s {'ok' if p['pass'] else 'FAIL'} "
                            f"{f(p['service_cpu_pct'])}% q{p['queue_high_water']}" for p in r["points"])
            out.append(f"- {r.get('target', 'service')}, batch {r['batch']}, pose rate {f(r['pose_rate_hz'])}: {pts}")
        out.append("")
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1])
