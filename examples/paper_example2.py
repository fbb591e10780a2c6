"""The paper's Example 2 (Sec. 6.1) through MovingCantileverBeam.fmu.

Writes the analogues of the paper's Figures 5-7 and 8 into out/ and prints the table of the
paper's reported figures against ours. Options: --fd (the paper's finite differences at
1/600 m instead of the default high-order finite elements), --quick (coarser sampling).

    python examples/paper_example2.py [--fd] [--quick]
"""

import sys

import paper

if __name__ == "__main__":
    paper.run(2, sys.argv[1:])
