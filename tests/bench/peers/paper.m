% The paper study of qcar in GNU Octave with the control package, for make
% bench-peers: the Table 1 quarter-car's modes (eig of A with vectors), its
% frequency response (body and wheel, 1000 log-spaced points 0.1-100 Hz:
% magnitude, dB, unwrapped phase, peaks), the response to the paper's pulse
% (0.8 m from 1 s to 2 s, 5 s at 1 ms, lsim with zero-order hold, all eight
% outputs), and the pulse response's spectrum against the analytic one
% (masked at 1 % of the pulse's peak, transmissibility, its peaks).  Prints
% what it found and the seconds the computation took after loading the
% package, so that whole-process and compute times can both be compared.
t_start = tic;
pkg load control
t_load = toc(t_start);
t0 = tic;
m1 = 45.4; m2 = 317.5; K = 22000; C = 1520; Kt = 192000;
A = [0 0 1 0; 0 0 0 1; -(K + Kt)/m1 K/m1 -C/m1 C/m1; K/m2 -K/m2 C/m2 -C/m2];
B = [0; 0; Kt/m1; 0];
% wheel, body, wheel_vel, body_vel, wheel_acc, body_acc, travel, tire
Cy = [eye(4); A(3, :); A(4, :); -1 1 0 0; 1 0 0 0];
Dy = [0; 0; 0; 0; Kt/m1; 0; 0; -1];
sys = ss(A, B, Cy, Dy);

% Modes
[V, L] = eig(A);
lam = diag(L);
wn = abs(lam);
zeta = -real(lam) ./ wn;
[wn, order] = sort(wn);
fn_hz = wn([1 3]) / (2 * pi);

% Frequency response of body and wheel
f = logspace(-1, 2, 1000);
H = squeeze(freqresp(sys([2 1], 1), 2 * pi * f)).';
mag = abs(H);
db = 20 * log10(mag);
phase = unwrap(angle(H)) * 180 / pi;
npeaks = 0;
for i = 1:2
  m = mag(:, i);
  npeaks += sum(m(2:end-1) > m(1:end-2) & m(2:end-1) > m(3:end));
end

% Pulse response
dt = 1e-3; n = 5001;
t = (0:n-1)' * dt;
q = 0.8 * (t >= 1 & t < 2);
y = lsim(sys, q, t);   % zero-order hold: the package's discretisation

% Spectrum
fk = (0:floor(n/2))' / (n * dt);
Q = fft(q)(1:numel(fk)) * dt;
Y = fft(y(:, [2 1]))(1:numel(fk), :) * dt;
Qa = 0.8 * sinc(fk) .* exp(-2i * pi * fk * 1.5);
Ha = squeeze(freqresp(sys([2 1], 1), 2 * pi * fk)).';
masked = abs(Q) < 0.01 * max(abs(Q)) | abs(Qa) < 0.01 * max(abs(Qa));
frf = Y ./ Q;
frf(masked, :) = 0;
nfound = 0;
for i = 1:2
  m = abs(frf(:, i));
  nfound += sum(m(2:end-1) > m(1:end-2) & m(2:end-1) > m(3:end));
end
t1 = toc(t0);
printf("octave: body %.4f Hz, wheel-hop %.4f Hz; body peak %.4f m; %d bode peaks, %d spectrum peaks; compute %.6f s, package %.6f s\n",
       fn_hz(1), fn_hz(2), max(y(:, 2)), npeaks, nfound, t1, t_load);
