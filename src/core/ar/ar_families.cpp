#include "ar/ar_families.hpp"

#include "util/name_table.hpp"

namespace gyrf::core {

namespace {

constexpr ArFamilyRow kMethods[] = {
    {0, "yw", "Yule-Walker"},
    {1, "burg", "Burg"},
    {2, "ls", "conditional least squares"},
    {3, "ml", "exact maximum likelihood (AR + white noise)"},
};
constexpr ArFamilyRow kCriteria[] = {
    {0, "aic", "Akaike information criterion"},
    {1, "bic", "Bayesian (Schwarz) information criterion"},
};
constexpr ArFamilyRow kDetrends[] = {
    {0, "none", "the series as given"},
    {1, "mean", "the mean removed"},
    {2, "linear", "the least-squares line removed"},
};
constexpr ArFamilyRow kOutlierModes[] = {
    {0, "off", "no detection"},
    {1, "flag", "Hampel detection, reported, data unchanged"},
    {2, "replace", "Hampel detection, each replaced by its window median"},
    {3, "reject", "Hampel detection, a series with any refused"},
};

constexpr auto value_of = [](const ArFamilyRow &r) { return r.value; };
static_assert(rows_in_value_order(kMethods, value_of) && rows_in_value_order(kCriteria, value_of) &&
                  rows_in_value_order(kDetrends, value_of) && rows_in_value_order(kOutlierModes, value_of),
              "AR family rows must sit in the order of their public values");

template <class F>
const ArFamilyRow *in_family(ArFamily family, F &&find)
{
    switch (family) {
    case ArFamily::method: return find(kMethods);
    case ArFamily::criterion: return find(kCriteria);
    case ArFamily::detrend: return find(kDetrends);
    case ArFamily::outliers: return find(kOutlierModes);
    }
    return nullptr;
}

} // namespace

const ArFamilyRow *find_ar_row(ArFamily family, int value)
{
    return in_family(family, [&](const auto &rows) { return row_of_value(rows, value); });
}

const ArFamilyRow *find_ar_row(ArFamily family, const char *name)
{
    return in_family(family, [&](const auto &rows) { return row_of_name(rows, name); });
}

} // namespace gyrf::core
