"""Runs AvaFrame's com2AB on an avalanche directory as its own runCom2AB.py
does (compute, shapefile, plots, report), timing the whole run and the
compute alone (com2AB.com2ABMain), and printing the peak memory.

Usage: python run_com2ab.py AVALANCHE_DIR   (in AvaFrame's environment)
"""
import resource
import sys
import time

from avaframe.com2AB import com2AB
from avaframe.in3Utils import cfgUtils

start = time.time()
main = com2AB.com2ABMain
compute = {}


def timed(*args, **kwargs):
    t = time.time()
    result = main(*args, **kwargs)
    compute["s"] = time.time() - t
    return result


com2AB.com2ABMain = timed
from avaframe.runCom2AB import runCom2AB  # noqa: E402  (after the timer is in place)

cfgUtils.getGeneralConfig()
runCom2AB(sys.argv[1])
total = time.time() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(f"AvaFrame com2AB: whole run {total:.2f} s, compute alone {compute['s']:.2f} s, peak memory {peak:.0f} MiB")
