"""Shared by the figure scripts of analysis/: a figure is saved under a temporary
name in the same folder and renamed into place, so a failed or interrupted drawing
never leaves a half-written png; SIGINT and SIGTERM end the script quietly (no
traceback) after that clean-up; run() turns any failure into one line of reason and a
documented exit status. usvbench removes the temporaries of a killed
script (.NAME.tmpPID) the next time a command takes the folder."""
import os
import signal
import sys
import threading
import time

# Exit statuses that usvbench turns into its warning (experiments/io/figures.cpp); the
# reason itself is the last line the script writes to stderr.
EXIT_NO_MATPLOTLIB = 3  # matplotlib or numpy cannot be imported
EXIT_IO = 4             # a result file cannot be read or a figure cannot be written (OSError)
EXIT_BAD_RESULTS = 5    # the result files do not hold what the script expects

NAME = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "plot"

def _stop(signum, _frame):
    sys.exit(128 + signum)  # unwinds through the finally clauses below


signal.signal(signal.SIGINT, _stop)
signal.signal(signal.SIGTERM, _stop)

# If usvbench itself is killed (SIGKILL: it cannot stop its child), the script
# notices that its parent changed within half a second and stops as on SIGTERM,
# so nothing keeps drawing into a folder whose lock is gone.
_PARENT = os.getppid()


def _watch_parent():
    while True:
        time.sleep(0.5)
        if os.getppid() != _PARENT:
            os.kill(os.getpid(), signal.SIGTERM)
            return


threading.Thread(target=_watch_parent, daemon=True).start()

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402
    import numpy  # noqa: F401,E402
except ImportError as e:
    print(f"{NAME}: cannot import matplotlib/numpy ({e}); install python3-matplotlib python3-numpy",
          file=sys.stderr)
    sys.exit(EXIT_NO_MATPLOTLIB)



def save_figure(fig, fig_dir, name, dpi):
    """Writes fig as fig_dir/name (png) atomically and closes it."""
    os.makedirs(fig_dir, exist_ok=True)
    tmp = os.path.join(fig_dir, ".%s.tmp%d" % (name, os.getpid()))  # the form usvbench cleans up
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        os.replace(tmp, os.path.join(fig_dir, name))
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
        plt.close(fig)


def run(main, *args):
    """Runs main(*args) and exits with its status; a failure becomes one line on stderr
    (the reason usvbench reports) and one of the exit statuses above."""
    try:
        rc = main(*args)
    except OSError as e:
        where = f" {e.filename}" if getattr(e, "filename", None) else ""
        print(f"{NAME}: cannot read or write{where}: {e.strerror or e}", file=sys.stderr)
        sys.exit(EXIT_IO)
    except Exception as e:  # noqa: BLE001 (any other failure: results not as expected)
        print(f"{NAME}: the results cannot be drawn: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(EXIT_BAD_RESULTS)
    sys.exit(rc or 0)
