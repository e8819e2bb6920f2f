#include "util/autocorrelation.hpp"

#include "util/default_init.hpp"
#include "util/huge_pages.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>

namespace gyrf::core {

namespace {

using Complex = std::complex<double>;
using Fft = Eigen::FFT<double>;

// out (cols x rows) = in (rows x cols) transposed, both row-major, in tiles
// that stay in the first-level cache.
void transpose(const Complex *in, Complex *out, std::size_t rows, std::size_t cols)
{
    constexpr std::size_t kTile = 32;
    for (std::size_t r0 = 0; r0 < rows; r0 += kTile)
        for (std::size_t c0 = 0; c0 < cols; c0 += kTile) {
            const std::size_t r1 = std::min(rows, r0 + kTile), c1 = std::min(cols, c0 + kTile);
            for (std::size_t r = r0; r < r1; ++r)
                for (std::size_t c = c0; c < c1; ++c)
                    out[c * rows + r] = in[r * cols + c];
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

// A transform of P = P1 P2 points as rows and columns. The forward one takes
// x[P2 n1 + n2] in a and leaves X[k1 + P1 k2] in a as the P1 x P2 matrix
// [k1][k2] (not in natural order: the autocorrelation only multiplies it
// pointwise); the inverse takes that layout back to natural order, unscaled.
class FourStep {
public:
    FourStep(std::size_t P1, std::size_t P2) : P1_(P1), P2_(P2), tw_(P1 * P2)
    {
        fft_.SetFlag(Fft::Unscaled);
    }

    void forward(Complex *a, Complex *b)
    {
        transpose(a, b, P1_, P2_); // b: [n2][n1]
        rows(b, a, P2_, P1_, false); // a: [n2][k1]
        tw_.apply(a, P2_, P1_, false);
        transpose(a, b, P2_, P1_); // b: [k1][n2]
        rows(b, a, P1_, P2_, false); // a: [k1][k2]
    }

    void inverse(Complex *a, Complex *b)
    {
        rows(a, b, P1_, P2_, true); // b: [k1][n2]
        tw_.apply(b, P1_, P2_, true);
        transpose(b, a, P1_, P2_); // a: [n2][k1]
        rows(a, b, P2_, P1_, true); // b: [n2][n1]
        transpose(b, a, P2_, P1_); // a: [n1][n2], natural order
    }

private:
    void rows(const Complex *in, Complex *out, std::size_t count, std::size_t len, bool inverse)
    {
        const auto n = static_cast<Eigen::Index>(len);
        for (std::size_t r = 0; r < count; ++r) {
            if (inverse)
                fft_.inv(out + r * len, in + r * len, n);
            else
                fft_.fwd(out + r * len, in + r * len, n);
        }
    }

    std::size_t P1_, P2_;
    Twiddles tw_;
    Fft fft_;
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

std::vector<double> autocorrelation(const double *u, std::size_t L, std::size_t lags)
{
    std::vector<double> R(lags, 0.0);
    if (L == 0 || lags == 0)
        return R;
    const std::size_t want = L + lags;
    // P = P1 P2 >= want, both factors about sqrt(want) and transform sizes.
    std::size_t P1 = 2, P2 = fft_size(want / 2 + 1);
    const double root = std::sqrt(static_cast<double>(want));
    for (std::size_t c = fft_size(static_cast<std::size_t>(root / 8.0) + 2); c <= 8 * root + 2; c = fft_size(c + 1)) {
        const std::size_t d = fft_size((want + c - 1) / c);
        if (c * d < P1 * P2 || (c * d == P1 * P2 && std::abs(std::log(static_cast<double>(c) / static_cast<double>(d))) <
                                                        std::abs(std::log(static_cast<double>(P1) / static_cast<double>(P2))))) {
            P1 = c;
            P2 = d;
        }
    }
    const std::size_t P = P1 * P2;
    UninitDoubles abuf, bbuf; // complex values, interleaved
    reserve_huge(abuf, 2 * P);
    reserve_huge(bbuf, 2 * P);
    abuf.resize(2 * P);
    bbuf.resize(2 * P);
    auto *a = reinterpret_cast<Complex *>(abuf.data());
    auto *b = reinterpret_cast<Complex *>(bbuf.data());
    for (std::size_t t = 0; t < L; ++t)
        a[t] = Complex(u[t], 0.0);
    std::fill(a + L, a + P, Complex(0.0, 0.0));
    FourStep fft(P1, P2);
    fft.forward(a, b);
    for (std::size_t k = 0; k < P; ++k)
        a[k] = Complex(std::norm(a[k]), 0.0);
    fft.inverse(a, b);
    const double scale = 1.0 / static_cast<double>(P);
    for (std::size_t k = 0; k < std::min(lags, L); ++k)
        R[k] = a[k].real() * scale;
    return R;
}

} // namespace gyrf::core
