//! Signal processing: amplitude spectra and peaks (SPEC.md section 13).
