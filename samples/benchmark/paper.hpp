#pragma once
// The paper's measurements (Ruzicka, GeForce GTX 960; LPV.md), to print beside ours.
#include <map>
#include <string>
#include <vector>

namespace bench {

struct PaperTable1Row {
    int rsm;
    double draw, inject_gs, inject_cs;
};
// Variant columns in the paper's order: GS gather, GS scatter, CS gather, CS scatter.
struct PaperVariantRow {
    int key;  // propagations (table 2) or LPV size (table 3)
    double gs_gather, gs_scatter, cs_gather, cs_scatter;
};

const std::vector<PaperTable1Row>& paper_table1();
const std::vector<PaperVariantRow>& paper_table2();
const std::vector<PaperVariantRow>& paper_table3();
// Our variant name -> the paper's value in a row.
double paper_value(const PaperVariantRow& row, const std::string& variant);

}  // namespace bench
