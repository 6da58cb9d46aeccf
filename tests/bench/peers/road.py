"""The road study of qcar in Python with NumPy and SciPy, for make
bench-peers: the Table 1 quarter-car on an ISO 8608 class C road at 20 m/s
(w = 2, no band).  The six RMS metrics by the Lyapunov equation
(scipy.linalg.solve_continuous_lyapunov) with the ISO 2631-1 Wk filter
appended; a 600 s realisation at 1 ms (random-phase synthesis) through
scipy.signal.lsim; Welch PSD estimates (Hann, 50 % overlap) of the body
acceleration.  Prints what it found and the seconds the computation took
after the imports."""
import time

t_start = time.perf_counter()
import numpy as np
from scipy import linalg, signal

t0 = time.perf_counter()
m1, m2, k, c, kt = 45.4, 317.5, 22000.0, 1520.0, 192000.0
gd0, n0, v, g = 256e-6, 0.1, 20.0, 9.80665
G0 = 4 * np.pi ** 2 * n0 ** 2 * gd0 * v     # one-sided PSD of the road velocity, m^2/s
# x = [tire deflection z1 - q, travel z2 - z1, z1', z2'], input q'
A = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, -1.0, 1.0],
              [-kt / m1, k / m1, -c / m1, c / m1], [0.0, -k / m2, c / m2, -c / m2]])
B = np.array([[-1.0], [0.0], [0.0], [0.0]])
acc = A[3:4, :]
w = lambda f: 2 * np.pi * f
w1, w2, w3, w4, w5, w6 = map(w, (0.4, 100.0, 12.5, 12.5, 2.37, 3.35))
q1 = q2 = 1 / np.sqrt(2)
sections = [([1, 0, 0], [1, w1 / q1, w1 ** 2]), ([w2 ** 2], [1, w2 / q2, w2 ** 2]),
            ([1 / w3, 1], [1 / w4 ** 2, 1 / (0.63 * w4), 1]),
            ([1, w5 / 0.91, w5 ** 2], [1, w6 / 0.91, w6 ** 2])]
Aa, Ba, Ca, Da = A, B, acc, np.zeros((1, 1))
for num, den in sections:
    As, Bs, Cs, Ds = signal.tf2ss(num, den)
    na, ns = Aa.shape[0], As.shape[0]
    Aa = np.block([[Aa, np.zeros((na, ns))], [Bs @ Ca, As]])
    Ba = np.vstack([Ba, Bs @ Da])
    Ca, Da = np.hstack([Ds @ Ca, Cs]), Ds @ Da
P = linalg.solve_continuous_lyapunov(Aa, -(G0 / 2) * (Ba @ Ba.T))
n = Aa.shape[0]
row = lambda i: np.eye(n)[i:i + 1]
rms = lambda Cr: float(np.sqrt((Cr @ P @ Cr.T)[0, 0]))
accx = np.hstack([acc, np.zeros((1, n - 4))])
tire = rms(row(0))
lyap = [rms(accx), rms(Ca), rms(row(1)), tire, kt * tire, kt * tire / ((m1 + m2) * g)]
t_lyap = time.perf_counter() - t0

# A realisation: random phases, amplitudes from the one-sided PSD of q.
t1 = time.perf_counter()
dt, T = 0.001, 600.0
N = int(round(T / dt)) + 1
f = np.fft.rfftfreq(N, dt)[1:]
Gq = gd0 * (f / v / n0) ** -2 / v                    # temporal PSD of q, m^2/Hz
rng = np.random.default_rng(1)
amp = np.sqrt(2 * Gq * (f[1] - f[0]))
t = np.arange(N) * dt
spec = np.zeros(N // 2 + 1, complex)
spec[1:] = amp * np.exp(1j * rng.uniform(0, 2 * np.pi, f.size)) * N / 2
q = np.fft.irfft(spec, N)
qdot = np.gradient(q, dt)
sys = signal.StateSpace(Aa, Ba, np.vstack([accx, Ca, row(1), row(0)]), np.zeros((4, 1)))
_, y, _ = signal.lsim(sys, qdot, t)
keep = t > 17.0
sim = [float(np.std(y[keep, i])) for i in range(4)]
fw, pw = signal.welch(y[keep, 0], fs=1 / dt, window='hann', nperseg=8192, noverlap=4096)
t_sim = time.perf_counter() - t1

print("SciPy road (class C, 20 m/s): Lyapunov body_acc %.6g, body_acc_wk %.6g m/s^2, "
      "travel %.6g m, tire_load %.6g N; simulated body_acc %.4g, body_acc_wk %.4g; "
      "imports %.3f s, Lyapunov %.2f ms, simulation + Welch %.3f s"
      % (lyap[0], lyap[1], lyap[2], lyap[4], sim[0], sim[1], t0 - t_start,
         1e3 * t_lyap, t_sim))
