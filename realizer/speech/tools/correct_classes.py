#!/usr/bin/python3
# Usage: correct_classes.py WORDS.tsv (train-timing --validate --words F; python3-numpy). Validation words only:
# never run it on held-out words.
"""Would a per-class correction of the network's durations help the whole-utterance share? For each way of
grouping the words (sentence of the utterance, kind of clause end, kind of word), a shift (or a scale) per
group fitted 5-fold by utterance on the residuals (espeak-ng's duration - ours), so every correction is
out of sample, shrunk towards 0 by lambda words."""
import os, sys, collections
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np

from validation_words import load, end_of, kind, share

rows, utts = load(sys.argv[1])
base, n = share(utts, lambda r: r['ours'])
print(f'validation words {n}, within 80 ms {base:.2f} %')

for u, rs in utts.items():
    sentence, words_before = 0, 0
    for k, r in enumerate(rs):
        nxt = rs[k + 1] if k + 1 < len(rs) else None
        r['kind'] = kind(r, nxt) or 'plain'
        r['mark'] = end_of(r['word']) or '-'
        r['sentence'] = min(sentence, 3)
        r['before'] = words_before
        sentence += r['sentence_end']
        words_before += 1
    for r in rs:
        r['after_words'] = len(rs) - r['index'] - 1

FOLDS = 5


def folds():
    keys = sorted(utts)
    return [set(keys[f::FOLDS]) for f in range(FOLDS)]


def evaluate(name, key, scale=False, lambdas=(0, 30, 300)):
    out = []
    for lam in lambdas:
        fixed = {}
        for test in folds():
            train = [r for r in rows if r['utterance'] not in test and r['after_words'] > 0 and abs(r['actual'] - r['ours']) < 0.2]  # espeak's events going backwards are no class's
            g = collections.defaultdict(lambda: [0.0, 0.0, 0])
            for r in train:
                k = key(r)
                if k is None: continue
                res = r['actual'] - r['ours']
                if scale:  # least squares of the residual on our duration: actual ~ ours * (1 + a)
                    g[k][0] += res * r['ours']; g[k][1] += r['ours'] ** 2
                else:
                    g[k][0] += res; g[k][1] += 1
                g[k][2] += 1
            for r in rows:
                if r['utterance'] not in test: continue
                k = key(r)
                if k is None or k not in g:
                    fixed[id(r)] = r['ours']
                    continue
                s, q, cnt = g[k]
                a = s / (q + lam * (np.mean([x['ours'] ** 2 for x in train[:200]]) if scale else lam))
                fixed[id(r)] = r['ours'] * (1 + a) if scale else r['ours'] + a
        up, _ = share(utts, lambda r: fixed[id(r)])
        out.append(f'lambda {lam}: {up:.2f} % ({up - base:+.2f})')
    print(f'  {name:55s} ' + '  '.join(out))


print('\nout-of-sample corrections (5-fold by utterance):')
evaluate('shift per sentence of the utterance', lambda r: r['sentence'])
evaluate('shift per sentence x clause-final or plain', lambda r: (r['sentence'], r['kind'] == 'plain'))
evaluate('scale per sentence of the utterance', lambda r: r['sentence'], scale=True)
evaluate('scale per sentence x clause-final or plain', lambda r: (r['sentence'], r['kind'] == 'plain'), scale=True)
evaluate('shift per kind of end and mark', lambda r: (r['kind'], r['mark']))
evaluate('shift per kind of end and mark x first sentence', lambda r: (r['kind'], r['mark'], r['sentence'] == 0))
evaluate('shift on sentence ends only, by sentence', lambda r: r['sentence'] if r['kind'] == 'sent-end' else None)

print('\nsigned mean residual (actual - ours) by sentence and kind (ms, words):')
g = collections.defaultdict(list)
for r in rows:
    if r['after_words'] > 0 and abs(r['actual'] - r['ours']) < 0.2: g[(r['sentence'], r['kind'])].append(r['actual'] - r['ours'])
for k, v in sorted(g.items()):
    print(f'  sentence {k[0]} {k[1]:10s} {np.mean(v) * 1000:+6.2f} ms  ({len(v)})')
