"""Cast aside (issue 16): when the pass end cannot take the excess, cast it beside the track."""
