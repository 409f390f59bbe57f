"""The value of one g, defined once. SI everywhere else; g only at the rig boundary, and explicitly.

>>> G_STANDARD, G_PAPER
(9.80665, 9.8)
"""

#: m/s^2, standard gravity (ISO 80000-3): one g of a rig level unless a file or spec says otherwise.
G_STANDARD = 9.80665
#: m/s^2, the paper's g (Sec. III: "1g = 1 x 9.8 m/s^2"): used to reproduce its tables.
G_PAPER = 9.8
