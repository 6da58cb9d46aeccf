"""The paper study of qcar in Python with NumPy and SciPy, for make
bench-peers: the Table 1 quarter-car's modes (eigenvalues and vectors of A),
its frequency response (body and wheel, 1000 log-spaced points 0.1-100 Hz:
magnitude, dB, unwrapped phase, peaks), the response to the paper's pulse
(0.8 m from 1 s to 2 s, 5 s at 1 ms, exact zero-order-hold discretisation,
all eight outputs), and the pulse response's spectrum against the analytic
one (masked at 1 % of the pulse's peak, transmissibility, its peaks).
Prints what it found and the seconds the computation took after the
imports, so that whole-process and compute times can both be compared."""
import time

t_start = time.perf_counter()
import numpy as np
from scipy import linalg, signal

t0 = time.perf_counter()
m1, m2, K, C, Kt = 45.4, 317.5, 22000.0, 1520.0, 192000.0
A = np.array([[0.0, 0.0, 1.0, 0.0],
              [0.0, 0.0, 0.0, 1.0],
              [-(K + Kt) / m1, K / m1, -C / m1, C / m1],
              [K / m2, -K / m2, C / m2, -C / m2]])
B = np.array([[0.0], [0.0], [Kt / m1], [0.0]])
# wheel, body, wheel_vel, body_vel, wheel_acc, body_acc, travel, tire
Cy = np.vstack([np.eye(4), A[2], A[3], [-1.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]])
Dy = np.array([[0.0], [0.0], [0.0], [0.0], [Kt / m1], [0.0], [0.0], [-1.0]])

# Modes
lam, V = linalg.eig(A)
wn = np.abs(lam)
zeta = -lam.real / wn
order = np.argsort(wn)
fn_hz = wn[order][[0, 2]] / (2 * np.pi)

# Frequency response of body and wheel
f = np.logspace(-1, 2, 1000)
s = 2j * np.pi * f
X = np.linalg.solve(s[:, None, None] * np.eye(4) - A, np.broadcast_to(B, (f.size, 4, 1)))
H = (Cy[[1, 0]] @ X)[:, :, 0] + Dy[[1, 0], 0]
mag = np.abs(H)
db = 20 * np.log10(mag)
phase = np.degrees(np.unwrap(np.angle(H), axis=0))
peaks = [signal.find_peaks(mag[:, i])[0] for i in range(2)]

# Pulse response
dt, n = 1e-3, 5001
t = np.arange(n) * dt
q = np.where((t >= 1.0) & (t < 2.0), 0.8, 0.0)
dsys = signal.cont2discrete((A, B, Cy, Dy), dt, method="zoh")
_, y, _ = signal.dlsim(dsys, q)

# Spectrum
Q = np.fft.rfft(q) * dt
Y = np.fft.rfft(y[:, [1, 0]], axis=0) * dt
fk = np.arange(Q.size) / (n * dt)
sk = 2j * np.pi * fk
Qa = 0.8 * 1.0 * np.sinc(fk * 1.0) * np.exp(-2j * np.pi * fk * 1.5)
Xa = np.linalg.solve(sk[:, None, None] * np.eye(4) - A, np.broadcast_to(B, (fk.size, 4, 1)))
Ha = (Cy[[1, 0]] @ Xa)[:, :, 0]
masked = (np.abs(Q) < 0.01 * np.abs(Q).max()) | (np.abs(Qa) < 0.01 * np.abs(Qa).max())
frf = np.where(masked[:, None], 0.0, Y / np.where(masked, 1.0, Q)[:, None])
found = [signal.find_peaks(np.abs(frf[:, i]))[0] for i in range(2)]
t1 = time.perf_counter()

print("scipy: body %.4f Hz, wheel-hop %.4f Hz; body peak %.4f m; %d bode peaks, "
      "%d spectrum peaks; compute %.6f s, imports %.6f s"
      % (fn_hz[0], fn_hz[1], y[:, 1].max(), sum(len(p) for p in peaks),
         sum(len(p) for p in found), t1 - t0, t0 - t_start))
