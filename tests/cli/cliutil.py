"""Plumbing the CLI test scripts share: run asekit, record named checks, exit
with the count of failures. Scripts in this folder `import cliutil` (their own
folder is on sys.path when Python runs them)."""
import subprocess
import sys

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


def finish():
    """Exits 1 when a check failed, else 0."""
    print('%d failed' % len(failures))
    sys.exit(1 if failures else 0)
