"""Plumbing the CLI test scripts share: run asekit, record named checks, leave
out (or under CI=true fail) a part whose corpus files or tools are missing, exit
with the count of failures. Scripts in this folder `import cliutil` (their own
folder is on sys.path when Python runs them)."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import needs  # noqa: E402

failures = []


def runner(binary, timeout=300):
    """run(*args) -> (exit code, stdout, stderr) of `binary args`, output decoded as UTF-8
    (bad bytes replaced); a run longer than timeout seconds raises TimeoutExpired."""
    def run(*args):
        p = subprocess.run([binary, *args], capture_output=True, text=True, errors='replace', timeout=timeout)
        return p.returncode, p.stdout, p.stderr
    return run


def check(name, cond, detail=''):
    """Prints `ok   name` or `FAIL name: detail` (detail cut to 2000 characters) and records a failure."""
    print(('ok   ' if cond else 'FAIL ') + name + ('' if cond else ': ' + str(detail)[:2000]))
    if not cond:
        failures.append(name)


def have(paths=(), tools=(), hint=''):
    """True when the corpus files and tools are there; else False, a failed check under CI=true and
    a SKIP line elsewhere (tests/needs.py)."""
    return needs.have(lambda cond, why: check(why, cond), paths, tools, hint)


def finish():
    """Exits 1 when a check failed, else 0."""
    print('%d failed' % len(failures))
    sys.exit(1 if failures else 0)
