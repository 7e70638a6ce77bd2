#!/usr/bin/env python3
"""Threshold sweep over `asr_eval --dump FILE`: every pass's scores per utterance, decided offline
with other utterance/word thresholds and word-loop factors, so tuning needs no second decoding run.
Usage: asr_sweep.py DUMP [--top N] [--holdout] [--max-left-out SECONDS]
--holdout: choose the thresholds on the even-numbered utterances only and report the odd-numbered ones
(held out) beside them, to see how much the choice fits the evaluation set itself."""
import argparse
import itertools

TARGETS = {"in-grammar (espeak-ng)": 0.95, "yes/no (real speakers)": 0.95, "out-of-grammar": 0.90}


def load(path):
    items = []
    for line in open(path):
        cols = line.rstrip("\n").split("\t")
        utts = []
        for u in cols[4:]:
            tries = []
            for a in filter(None, u.split(";")):
                p, text, *scores = a.split(":")
                llr, worst, whole, left_out = (list(map(float, scores)) + [0.0, 0.0])[:4]
                tries.append((p, text, llr, worst, whole, left_out))
            utts.append(tries)
        items.append((cols[0], cols[1], cols[2], cols[3], utts))
    return items


MAX_LEFT_OUT = 0.25  # seconds (RecognizerOptions::max_speech_left_out; --max-left-out)


def decide(utts, u, w, f, a):
    texts = []
    for tries in utts:
        for p, text, llr, worst, whole, left_out in tries:
            k = 1.0 if p == "closed" else f
            if llr <= u * k and worst <= w * k and whole <= a * k and left_out <= MAX_LEFT_OUT:
                texts.append(text)
                break
    return " ".join(texts) if texts else None


def score(items, u, w, f, a):
    sets = {}
    for s, _, ref, g, utts in items:
        t = decide(utts, u, w, f, a)
        if g == "firsttime" and t == "yeah":
            t = "yes"
        ok = (t is None) if ref == "" else (t == ref)
        key = "out-of-grammar" if s.startswith("out-of-grammar") else s
        n, c = sets.get(key, (0, 0))
        sets[key] = (n + 1, c + ok)
    return {k: c / n for k, (n, c) in sets.items()}


def main():
    global MAX_LEFT_OUT
    ap = argparse.ArgumentParser()
    ap.add_argument("dump")
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("--holdout", action="store_true")
    ap.add_argument("--max-left-out", type=float, default=0.25)
    args = ap.parse_args()
    MAX_LEFT_OUT = args.max_left_out
    items = load(args.dump)
    tune, held = (items[0::2], items[1::2]) if args.holdout else (items, [])
    rows = []
    for u, w, f, a in itertools.product(range(30, 80, 2), range(40, 160, 10), (0.5, 0.6, 0.75, 1.0), (15, 20, 25, 30, 35, 40, 45, 50, 60, 1e9)):
        r = score(tune, u, w, f, a)
        worst = min(r.get(k, 1) / t for k, t in TARGETS.items())
        rows.append((worst, u, w, f, a, r))
    rows.sort(key=lambda x: -x[0])
    for worst, u, w, f, a, r in rows[: args.top]:
        print(f"{worst:.3f} u={u} w={w} f={f} whole={a:g} " + " ".join(f"{k}={v:.3f}" for k, v in sorted(r.items())))
        if held:
            print("      held out: " + " ".join(f"{k}={v:.3f}" for k, v in sorted(score(held, u, w, f, a).items())))


if __name__ == "__main__":
    main()
