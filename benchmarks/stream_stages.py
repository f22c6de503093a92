"""Where one fresh `sinscli integrate` spends its time (run by bench_stream as a child):
``python stream_stages.py RECORD OUT``.

Wall time of the start-up (interpreter and imports) and of the run; the CPU seconds
(``time.thread_time``, so a busy machine does not inflate them) of each stage, measured
in the thread that runs it — reading (decode and check, the reader thread), integrating
(the main thread), the output columns (the fused pass, its thread), encoding and writing
(the writer thread) — and the final fsync and rename (wall time: they wait on the disk). The stages overlap on two cores: the
run's wall time approaches half their sum at best.
"""

from __future__ import annotations

import collections
import sys
import time

T_START = time.perf_counter()

from sinscli.cli.main import cli  # noqa: E402  (after the clock starts)

import sinscli.io.atomic as atomic  # noqa: E402
import sinscli.pipeline.output as output  # noqa: E402
import sinscli.stream.engine as engine  # noqa: E402
import sinscli.stream.sink as sink  # noqa: E402
import sinscli.stream.source as source  # noqa: E402

CPU: dict[str, float] = collections.defaultdict(float)


def _timed(name, fn, clock=time.thread_time):
    def call(*args, **kwargs):
        t = clock()
        try:
            return fn(*args, **kwargs)
        finally:
            CPU[name] += clock() - t
    return call


def _timed_batches(fn):
    def batches(self, *args, **kwargs):
        it = fn(self, *args, **kwargs)
        while True:
            t = time.thread_time()
            try:
                item = next(it)
            except StopIteration:
                return
            finally:
                CPU["read (decode, check)"] += time.thread_time() - t
            yield item
    return batches


def main() -> None:
    src, out = sys.argv[1], sys.argv[2]
    source.TableStream.batches = _timed_batches(source.TableStream.batches)
    engine.AttitudeStream.push = _timed("integrate (kernel, windows)", engine.AttitudeStream.push)
    output.Output._write = _timed("output columns (fused pass)", output.Output._write)
    sink.TableSink._write = _timed("encode and write", sink.TableSink._write)
    atomic._fsync = _timed("fsync (wall)", atomic._fsync, time.perf_counter)
    atomic._rename = _timed("rename (wall)", atomic._rename, time.perf_counter)
    t0 = time.perf_counter()
    c0 = time.process_time()
    cli.main(["integrate", src, "-m", "SAKS3h4", "--initial", "truth", "-o", out, "--force",
              "-q"], standalone_mode=False)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"one fresh run: start-up {t0 - T_START:.3f} s (imports after the interpreter), "
          f"run {wall:.3f} s wall, {cpu:.3f} s CPU in all threads; CPU s by stage:")
    print("; ".join(f"{k} {v:.3f}" for k, v in sorted(CPU.items(), key=lambda kv: -kv[1])))


if __name__ == "__main__":
    main()
