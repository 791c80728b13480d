"""Post-processing of results datasets and of computed tables; nothing here runs a model.

Force spectra (:mod:`.spectrum`), the characteristic frequencies of a scenario
(:mod:`.characteristic`), the spectrum choice and summary of a run (:mod:`.summary`), the
figures of a run (:mod:`.plots`) and the paper's figures from computed receptances and Green's
functions (:mod:`.figures`).
"""
