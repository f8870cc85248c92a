//! FMI 2.0 model description (filled by the FMU issue).
