#pragma once
// The seed agreement of the Jagodnik 2010 study (§2.3.1, §3.1): the generic
// comparison of runs (studies/study/seed_agreement.h) beside the paper's
// largest gain difference.
#include <string>
#include <vector>

#include "studies/study/seed_agreement.h"

namespace fesarm {

// Markdown table of the rows of controllers with two or more runs, beside the
// paper's §3.1 value, and a sentence per run; empty if no controller has two runs.
std::string seed_agreement_markdown(const std::vector<SeedAgreement>& rows);
// seed_agreement_table with the column paper_largest_gain_difference_percent.
std::string seed_agreement_csv(const std::vector<SeedAgreement>& rows);

}  // namespace fesarm
