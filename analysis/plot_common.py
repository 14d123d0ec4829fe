"""Shared by the figure scripts of analysis/: a figure is saved under a temporary
name in the same folder and renamed into place, so a failed or interrupted drawing
never leaves a half-written png; SIGINT and SIGTERM end the script quietly (no
traceback) after that clean-up. usvbench removes the temporaries of a killed
script (.NAME.tmpPID) the next time a command takes the folder."""
import os
import signal
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _stop(signum, _frame):
    sys.exit(128 + signum)  # unwinds through the finally clauses below


signal.signal(signal.SIGINT, _stop)
signal.signal(signal.SIGTERM, _stop)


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
