"""What the paper's figure captions call each built-in rule set."""

from __future__ import annotations

# Figures 4, 5, 6, 8, 9, 10: "Trigger ambiguity", "Bias ambiguity", "Partial ambiguity",
# "Bias-scrambling, trigger-scrambling", "Bias-scrambling, trigger-ambiguous",
# "Bias-ambiguous, trigger-scrambling".
CAPTIONS = {
    "f1": "trigger-ambiguous",
    "f2": "bias-ambiguous",
    "f3": "partially ambiguous",
    "f4": "bias-scrambling, trigger-scrambling",
    "f5": "bias-scrambling, trigger-ambiguous",
    "f6": "bias-ambiguous, trigger-scrambling",
}
