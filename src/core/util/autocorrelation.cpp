#include "util/autocorrelation.hpp"


#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>

namespace gyrf::core {

namespace {

using Complex = std::complex<double>;
using Fft = Eigen::FFT<double>;

// a (Q x Q, row-major) transposed in place, in pairs of tiles that stay in
// the first-level cache.
void transpose(Complex *a, std::size_t Q)
{
    constexpr std::size_t kTile = 32;
    for (std::size_t r0 = 0; r0 < Q; r0 += kTile)
        for (std::size_t c0 = r0; c0 < Q; c0 += kTile) {
            const std::size_t r1 = std::min(Q, r0 + kTile), c1 = std::min(Q, c0 + kTile);
            for (std::size_t r = r0; r < r1; ++r)
                for (std::size_t c = std::max(c0, r + 1); c < c1; ++c)
                    std::swap(a[r * Q + c], a[c * Q + r]);
        }
}

// exp(-2 pi i j / P) for any j < P as the product of two table entries
// (j = hi 4096 + lo): each exact to about two roundings, where a running
// product of one root would drift by ~P roundings.
class Twiddles {
public:
    explicit Twiddles(std::size_t P) : lo_(kLo), hi_(P / kLo + 1)
    {
        const double step = -2.0 * M_PI / static_cast<double>(P);
        for (std::size_t j = 0; j < kLo; ++j)
            lo_[j] = std::polar(1.0, step * static_cast<double>(j));
        for (std::size_t j = 0; j < hi_.size(); ++j)
            hi_[j] = std::polar(1.0, step * static_cast<double>(j * kLo));
    }
    // exp(-2 pi i j / P), j < P.
    Complex root(std::size_t j) const { return hi_[j / kLo] * lo_[j % kLo]; }
    // Multiplies data[r * cols + c] by exp(-+2 pi i r c / P) (rows * cols = P).
    void apply(Complex *data, std::size_t rows, std::size_t cols, bool inverse) const
    {
        for (std::size_t r = 0; r < rows; ++r) {
            Complex *row = data + r * cols;
            std::size_t idx = 0; // r c, advanced by r (< P: r < rows, c < cols)
            for (std::size_t c = 0; c < cols; ++c) {
                Complex w = hi_[idx / kLo] * lo_[idx % kLo];
                if (inverse)
                    w = std::conj(w);
                row[c] *= w;
                idx += r;
            }
        }
    }

private:
    static constexpr std::size_t kLo = 4096;
    std::vector<Complex> lo_, hi_;
};

// A transform of P = Q^2 points as rows and columns, in place. The forward
// one takes x[Q n1 + n2] and leaves X[k1 + Q k2] as the matrix [k1][k2] (not
// in natural order: the autocorrelation only multiplies it pointwise); the
// inverse takes that layout back to natural order, unscaled.
class FourStep {
public:
    explicit FourStep(std::size_t Q) : Q_(Q), tw_(Q * Q), row_(Q) { fft_.SetFlag(Fft::Unscaled); }

    void forward(Complex *a)
    {
        transpose(a, Q_);              // [n2][n1]
        rows(a, false);                // [n2][k1]
        tw_.apply(a, Q_, Q_, false);
        transpose(a, Q_);              // [k1][n2]
        rows(a, false);                // [k1][k2]
    }

    void inverse(Complex *a)
    {
        rows(a, true);                 // [k1][n2]
        tw_.apply(a, Q_, Q_, true);
        transpose(a, Q_);              // [n2][k1]
        rows(a, true);                 // [n2][n1]
        transpose(a, Q_);              // [n1][n2], natural order
    }

private:
    void rows(Complex *a, bool inverse)
    {
        const auto n = static_cast<Eigen::Index>(Q_);
        for (std::size_t r = 0; r < Q_; ++r) {
            Complex *row = a + r * Q_;
            std::copy_n(row, Q_, row_.data());
            if (inverse)
                fft_.inv(row, row_.data(), n);
            else
                fft_.fwd(row, row_.data(), n);
        }
    }

    std::size_t Q_;
    Twiddles tw_;
    Fft fft_;
    std::vector<Complex> row_;
};

} // namespace

std::size_t fft_size(std::size_t want)
{
    std::size_t best = ~std::size_t(0);
    for (std::size_t p5 = 1; p5 < 2 * want + 2; p5 *= 5)
        for (std::size_t p35 = p5; p35 < 2 * want + 2; p35 *= 3) {
            std::size_t n = p35 * 2;
            while (n < want)
                n *= 2;
            best = std::min(best, n);
        }
    return best;
}

std::size_t autocorrelation_size(std::size_t L, std::size_t lags)
{
    // A real transform of P = 2 H points as a complex one of H = Q^2 points,
    // v_j = u_{2j} + i u_{2j+1} (half the memory and work of a complex
    // transform of u); Q a transform size and the matrix square, so that the
    // transposes run in place and the buffer is all the memory.
    const auto root = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(L + lags) / 2.0)));
    const std::size_t Q = fft_size(root);
    return 2 * Q * Q;
}

void autocorrelation_in_place(double *buffer, std::size_t P, std::size_t L, std::size_t lags, double *R)
{
    if (L == 0 || lags == 0) {
        std::fill(R, R + lags, 0.0);
        return;
    }
    const auto Q = static_cast<std::size_t>(std::llround(std::sqrt(static_cast<double>(P / 2))));
    const std::size_t H = Q * Q;
    auto *a = reinterpret_cast<Complex *>(buffer);
    FourStep fft(Q);
    fft.forward(a); // V[k] at a[(k mod Q) Q + k / Q]
    // Per pair k, k' = H - k (mod H): U[k] = E + W^k O with E = (V[k] +
    // conj V[k']) / 2, O = (V[k] - conj V[k']) / 2i (the even and odd samples'
    // spectra), W = exp(-2 pi i / P); G = |U|^2 at k and k + H; then the
    // half-size spectrum of the autocorrelation r = IDFT_P(G) packed the same
    // way, Z[k] = (G[k] + G[k+H]) / 2 + i (G[k] - G[k+H]) W^-k / 2, whose
    // inverse is r_{2j} + i r_{2j+1} (times H).
    const Twiddles wp(P);
    auto packed = [&](std::size_t k, Complex v, Complex v_partner) {
        const Complex E = 0.5 * (v + std::conj(v_partner));
        const Complex O = Complex(0.0, -0.5) * (v - std::conj(v_partner));
        const Complex w = wp.root(k), wO = w * O;
        const double g = std::norm(E + wO), g_h = std::norm(E - wO);
        return Complex(0.5 * (g + g_h), 0.0) + Complex(0.0, 1.0) * (0.5 * (g - g_h) * std::conj(w));
    };
    auto pair = [&](std::size_t ka, std::size_t pa, std::size_t kb, std::size_t pb) {
        const Complex va = a[pa], vb = a[pb];
        a[pa] = packed(ka, va, vb);
        if (pb != pa)
            a[pb] = packed(kb, vb, va);
    };
    // Row k1 holds k = k1 + Q k2; its partners are in row Q - k1 reversed
    // ((Q - k1, Q - 1 - k2)), or for k1 = 0 in row 0 ((0, (Q - k2) mod Q)).
    for (std::size_t k2 = 0; k2 < Q; ++k2) {
        const std::size_t k2b = (Q - k2) % Q;
        if (k2 <= k2b)
            pair(Q * k2, k2, Q * k2b, k2b);
    }
    for (std::size_t k1 = 1; k1 <= Q / 2; ++k1) {
        const std::size_t k1b = Q - k1;
        for (std::size_t k2 = 0; k2 < Q; ++k2) {
            const std::size_t k2b = Q - 1 - k2;
            if (k1b == k1 && k2 > k2b)
                break; // the middle row pairs with itself: each pair once
            pair(k1 + Q * k2, k1 * Q + k2, k1b + Q * k2b, k1b * Q + k2b);
        }
    }
    fft.inverse(a);
    const double scale = 1.0 / static_cast<double>(H); // r = (1/P) sum G W^-nk; the inverse gives H z
    for (std::size_t k = 0; k < lags; ++k)
        R[k] = k < L ? (k % 2 == 0 ? a[k / 2].real() : a[k / 2].imag()) * scale : 0.0;
}

} // namespace gyrf::core
