"""What the example reports (bench/nmpc_report.py, bench/mhe_report.py)
share: their arguments, the out-of-tree build of an example against the
installed package, the machine's name and the finishing of a figure."""
import argparse
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def arguments(doc, work, runs):
    """--build, --docs, --work (default work) and --runs (default runs)."""
    p = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    p.add_argument("--work", default=work)
    p.add_argument("--runs", type=int, default=runs)
    return p.parse_args()


def build(build_dir, work, example, name, options, board=None):
    """Configures and builds the example (a directory) into WORK/NAME against
    the package installed once into WORK/prefix, with the cmake options
    (-D...), as firmware for board when given; returns the build directory."""
    prefix = os.path.join(work, "prefix")
    if not os.path.isdir(prefix):
        run(["cmake", "--install", build_dir, "--prefix", prefix])
    out = os.path.join(work, name)
    args = ["cmake", "-S", example, "-B", out, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
            "-DCMAKE_PREFIX_PATH=" + prefix] + list(options)
    if board:
        args.append("-DCMAKE_TOOLCHAIN_FILE=" + os.path.join(prefix, "share", "irkgen", "toolchains",
                                                             "arm-none-eabi.cmake"))
    run(args)
    run(["cmake", "--build", out])
    return out


def cpu_name():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def finish_figure(fig, axes, title, path, plt):
    """Legends and grids on every axis, the title, and the SVG without a date
    (byte-identical reruns)."""
    for ax in axes:
        ax.legend(fontsize=7, ncol=2)
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, metadata={"Date": None})
    plt.close(fig)
