# The yardstick of tests/bench_plot.sh: the same figure as `maglev plot run.csv`
# (two accelerations against time, 8 x 5 in at 200 dpi) with matplotlib (Agg).
import sys, numpy as np, matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt
d = np.genfromtxt(sys.argv[1], delimiter=',', names=True, comments='#')
fig, ax = plt.subplots(figsize=(8, 5), dpi=200)
ax.plot(d['t_s'], d['body_acc_ms2'], label='car body acceleration')
ax.plot(d['t_s'], d['frame_acc_ms2'], label='frame acceleration')
ax.set_xlabel('time [s]'); ax.set_ylabel('acceleration [m/s^2]'); ax.legend(); ax.set_title('time history')
fig.savefig(sys.argv[2])
