% Octave smoke test of the SWIG module: identify, filter and Allan-analyse a
% small AR(2) + noise series; expected values are closed forms or the model's.
gyrf;
randn('seed', 1);
n = 4000;
w = randn(n, 1);
z = zeros(n, 1);
for k = 3:n
  z(k) = 0.5235 * z(k-1) - 0.2411 * z(k-2) + w(k);
end
y = z + sqrt(0.5) * randn(n, 1);
failures = 0;
function r = report(desc, ok)
  if ok
    printf('ok - %s\n', desc);
  else
    printf('not ok - %s\n', desc);
  end
  r = !ok;
end

ar = gyrf.gyrf_ar();
ar.set_param(gyrf.GYRF_AR_PARAM_ORDER, 2);
ar.identify(y, 10.0);
coef = ar.get_array(gyrf.GYRF_AR_COEF);
% Yule-Walker on AR(2) + noise: attenuated toward 0 but the right sign and order.
failures += report(sprintf('identify: AR(2) coef %.3f %.3f', coef(1), coef(2)), numel(coef) == 2 && coef(1) > 0.2 && coef(2) < 0);

g = gyrf.gyrf_estimator(gyrf.GYRF_METHOD_KF, [0.5235, -0.2411], 1.0, 0.5, 10.0, 0);
drift = g.push_block(y);
rmse = sqrt(mean((drift - z).^2));
% The stationary KF error of this model is 0.585 (steady-state posterior sd, as in
% the C tests); over 4000 samples the RMSE lies within 10 % of it.
failures += report(sprintf('filter: KF RMSE %.3f near 0.585', rmse), abs(rmse - 0.585) < 0.06);
s = g.estimate(0);
failures += report('estimate: samples counted', s.samples == n);

a = gyrf.gyrf_allan();
x = randn(100000, 1);
a.compute(x, 100.0);
dev = a.get_array(gyrf.GYRF_ALLAN_DEV);
% White rate noise of sd 1 at 100 Hz: ADEV(tau0) = 1, N = 0.1.
[N, sigma] = a.noise(gyrf.GYRF_NOISE_FIT, gyrf.GYRF_NOISE_N);
failures += report(sprintf('allan: dev(tau0) %.4f, N %.5f +- %.5f', dev(1), N, sigma), abs(dev(1) - 1) < 0.01 && abs(N - 0.1) < 3 * sigma);

try
  a.compute([1; NaN; 3; 4], 100.0);
  failures += report('NaN raises', false);
catch err
  failures += report(['NaN raises: ' err.message], !isempty(strfind(err.message, 'sample 1 is not finite')));
end
if failures
  exit(1);
end
